#include "core/io/ply/ply_vertex_layout.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace asbuilt::io {
namespace {

PlyElement Vertex(std::vector<PlyProperty> props) {
  PlyElement e;
  e.name = "vertex";
  e.count = 1;
  e.properties = std::move(props);
  return e;
}

PlyProperty P(const char* name, ScalarType t = ScalarType::kFloat32) { return {name, t, false, ScalarType::kUInt8}; }

class PlyVertexLayoutTest : public ::testing::Test {
 protected:
  void SetUp() override {
    asbuilt::testing::WriteFile(dir_.File("f.ply"), "x");
    reader_ = FileReader::Open(dir_.File("f.ply")).value();
  }
  asbuilt::testing::TempDir dir_;
  std::unique_ptr<FileReader> reader_;
};

TEST_F(PlyVertexLayoutTest, OffsetsSkipListsAndTargetsFollowNames) {
  auto layout = MakePlyVertexLayout(
      Vertex({P("Z", ScalarType::kFloat64), {"idx", ScalarType::kInt32, true, ScalarType::kUInt8}, P("x"),
              P("y"), P("reflectance", ScalarType::kUInt16), P("intensity"), P("Classification", ScalarType::kUInt8)}),
      *reader_);
  ASSERT_TRUE(layout.ok()) << layout.error().message;
  EXPECT_EQ(layout->skipped_lists, std::vector<std::string>{"idx"});
  ASSERT_EQ(layout->fields.size(), 6u);
  EXPECT_EQ(layout->packed_offsets, (std::vector<size_t>{0, 8, 12, 16, 18, 22}));
  EXPECT_EQ(layout->packed_size, 23u);
  EXPECT_EQ(layout->fields[0].target, PointTarget::kZ);  // names are case-insensitive
  EXPECT_EQ(layout->fields[3].target, PointTarget::kIntensity);
  // The second intensity-like property is kept under its own name.
  EXPECT_EQ(layout->fields[4].target, PointTarget::kExtra);
  EXPECT_EQ(layout->fields[4].extra_name, "intensity");
  EXPECT_EQ(layout->fields[5].target, PointTarget::kLabel);
}

TEST_F(PlyVertexLayoutTest, PartialColourIsExtra) {
  auto layout = MakePlyVertexLayout(Vertex({P("x"), P("y"), P("z"), P("red", ScalarType::kUInt8),
                                            P("green", ScalarType::kUInt8)}),
                                    *reader_);
  ASSERT_TRUE(layout.ok());
  EXPECT_EQ(layout->fields[3].target, PointTarget::kExtra);
  EXPECT_EQ(layout->fields[3].extra_name, "red");
}

TEST_F(PlyVertexLayoutTest, MissingCoordinateIsAnError) {
  auto layout = MakePlyVertexLayout(Vertex({P("x"), P("z")}), *reader_);
  ASSERT_FALSE(layout.ok());
  EXPECT_EQ(layout.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(layout.error().message.find("no 'y' property"), std::string::npos);
  EXPECT_NE(layout.error().message.find("byte"), std::string::npos);
}

}  // namespace
}  // namespace asbuilt::io
