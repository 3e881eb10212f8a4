#include "core/bim/ifc4_component_writer.h"

#include <gtest/gtest.h>

namespace asbuilt::bim {
namespace {

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

IfcComponent UnitCubeAt(const Eigen::Vector3d& o) {
  IfcComponent c;
  c.id = "BC-1";
  c.object_type = "bent cap";
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  c.faces = {{o, o + y, o + x + y, o + x}, {o + z, o + x + z, o + x + y + z, o + y + z}, {o, o + x, o + x + z, o + z},
             {o + y, o + y + z, o + x + y + z, o + x + y}, {o, o + z, o + y + z, o + y}, {o + x, o + x + y, o + x + y + z, o + x + z}};
  c.lengths = {{"OverallLength", 1.0}};
  return c;
}

TEST(Ifc4ComponentWriter, WritesABeamWithItsFacesLocalToTheOrigin) {
  IfcProjectInfo info;
  info.origin = Eigen::Vector3d(500000.0, 4000000.0, 20.0);
  info.crs = "EPSG:32633";
  info.guid_key = "job_1";
  auto text = Ifc4ComponentText(UnitCubeAt(info.origin + Eigen::Vector3d(0.25, 0.5, 0.0)), info);
  ASSERT_TRUE(text.ok()) << text.error().ToString();
  EXPECT_EQ(text->find("ISO-10303-21;"), 0u);
  EXPECT_EQ(Count(*text, "IFCBEAM("), 1u);
  EXPECT_EQ(Count(*text, "IFCFACE("), 6u);
  EXPECT_EQ(Count(*text, "IFCPOLYLOOP("), 6u);
  EXPECT_NE(text->find("IFCMAPCONVERSION(#"), std::string::npos);
  EXPECT_NE(text->find("500000.,4000000.,20.,"), std::string::npos);
  // Vertices relative to the origin keep their exact offsets.
  EXPECT_NE(text->find("IFCCARTESIANPOINT((1.25,1.5,1.))"), std::string::npos);
  EXPECT_NE(text->find("'Pset_AsBuiltMeasurement'"), std::string::npos);
  EXPECT_NE(text->find("'bent cap'"), std::string::npos);
  auto again = Ifc4ComponentText(UnitCubeAt(info.origin + Eigen::Vector3d(0.25, 0.5, 0.0)), info);
  EXPECT_EQ(*again, *text);  // deterministic
}

TEST(Ifc4ComponentWriter, RejectsDegenerateComponents) {
  IfcProjectInfo info;
  IfcComponent none;
  EXPECT_EQ(Ifc4ComponentText(none, info).error().code, ErrorCode::kInvalidArgument);
  IfcComponent thin = UnitCubeAt(Eigen::Vector3d::Zero());
  thin.faces[2].resize(2);
  auto t = Ifc4ComponentText(thin, info);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("face 2"), std::string::npos);
  IfcComponent nan = UnitCubeAt(Eigen::Vector3d::Zero());
  nan.faces[0][0].x() = NAN;
  EXPECT_FALSE(Ifc4ComponentText(nan, info).ok());
  IfcComponent bad_text = UnitCubeAt(Eigen::Vector3d::Zero());
  bad_text.id = "\xff\xfe";
  EXPECT_FALSE(Ifc4ComponentText(bad_text, info).ok());
}

}  // namespace
}  // namespace asbuilt::bim
