#include "core/cad/step_writer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "core/cad/step_reader.h"
#include "tests/support/test_support.h"

namespace asbuilt::cad {
namespace {

using asbuilt::testing::ReadFile;
using asbuilt::testing::TempDir;
using asbuilt::testing::WriteFile;

// "'name'" as the error messages quote it (built with append: GCC 12 at -O3
// warns falsely about "'" + std::string + "'").
std::string Quoted(const std::string& name) {
  std::string out(1, '\'');
  out.append(name).push_back('\'');
  return out;
}

const Eigen::Vector3d kGeoOffset(500000.0, 4000000.0, 0.0);

CylinderSolid Pipe(std::string name, Eigen::Vector3d start, Eigen::Vector3d direction,
                   double radius, double length) {
  return CylinderSolid{std::move(name), start, direction.normalized(), radius, length};
}

// Georeferenced pipes in three orientations, radii from NPS 3/4 to NPS 24.
std::vector<CylinderSolid> RackPipes() {
  return {
      Pipe("P1", kGeoOffset + Eigen::Vector3d(12.3456789, 7.6543211, 3.25), {1, 0, 0}, 0.0133350, 8.5),
      Pipe("P2", kGeoOffset + Eigen::Vector3d(-3.000123, 45.987654, 0.5), {0, 0, 1}, 0.3048, 4.125),
      Pipe("P3", kGeoOffset + Eigen::Vector3d(101.1, -0.00042, 6.75), {0.6, 0.8, 0.05}, 0.0571500, 23.7),
  };
}

// Worst distances between a read-back face and the truth it was written from.
struct Deviation {
  double radius_rel = 0, length_rel = 0, direction_sin = 0, start_abs = 0, axis_offset = 0;
};

Deviation Compare(const CylinderSolid& truth, const StepCylinderFace& face) {
  const Eigen::Vector3d d = truth.direction.normalized();
  Deviation out;
  out.radius_rel = std::abs(face.radius - truth.radius) / truth.radius;
  // The cylinder surface may be parameterised either way along the axis.
  const double sign = face.direction.dot(d) >= 0 ? 1.0 : -1.0;
  out.direction_sin = face.direction.cross(d).norm();
  const double t0 = sign > 0 ? face.axial_min : -face.axial_max;
  const Eigen::Vector3d start = face.axis_point + sign * t0 * face.direction;
  out.start_abs = (start - truth.start).norm();
  out.length_rel = std::abs((face.axial_max - face.axial_min) - truth.length) / truth.length;
  const Eigen::Vector3d off = face.axis_point - truth.start;
  out.axis_offset = (off - off.dot(d) * d).norm();  // distance of the read axis from the true one
  return out;
}

TEST(StepWriter, GeoreferencedCylindersReadBackExactlyWithNames) {
  TempDir dir;
  const std::string path = dir.File("pipes.step");
  StepModel model;
  model.cylinders = RackPipes();
  ASSERT_TRUE(WriteStep(path, model).ok());

  auto read = ReadStep(path);
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  EXPECT_EQ(read->file_length_unit, "metre");
  ASSERT_EQ(read->shapes.size(), model.cylinders.size());
  for (size_t i = 0; i < model.cylinders.size(); ++i) {
    const StepShape& shape = read->shapes[i];
    const CylinderSolid& truth = model.cylinders[i];
    EXPECT_EQ(shape.name, truth.name);
    EXPECT_EQ(shape.solid_count, 1) << truth.name;
    EXPECT_EQ(shape.planar_face_count, 2) << truth.name;  // the two end caps
    ASSERT_EQ(shape.cylinder_faces.size(), 1u) << truth.name;
    const Deviation dev = Compare(truth, shape.cylinder_faces[0]);
    EXPECT_LT(dev.radius_rel, 1e-6) << truth.name;
    EXPECT_LT(dev.length_rel, 1e-6) << truth.name;
    EXPECT_LT(dev.direction_sin, 1e-6) << truth.name;
    // OCCT prints 13 significant digits: 1 um at y = 4 000 000 m.
    EXPECT_LT(dev.start_abs, 1e-5) << truth.name;
    EXPECT_LT(dev.axis_offset, 1e-5) << truth.name;
  }
}

TEST(StepWriter, FileDeclaresAp214AndMetres) {
  TempDir dir;
  const std::string path = dir.File("pipes.step");
  StepModel model;
  model.cylinders = RackPipes();
  ASSERT_TRUE(WriteStep(path, model).ok());
  const std::string text = ReadFile(path);
  EXPECT_NE(text.find("ISO-10303-21;"), std::string::npos);
  EXPECT_NE(text.find("AUTOMOTIVE_DESIGN { 1 0 10303 214"), std::string::npos);
  EXPECT_NE(text.find("SI_UNIT($,.METRE.)"), std::string::npos);
  EXPECT_EQ(text.find(".MILLI."), std::string::npos);
  // The georeferenced coordinates appear as written, not scaled.
  EXPECT_NE(text.find("5.000123456789E+05"), std::string::npos);  // P1's x = 500012.3456789
  EXPECT_NE(text.find("PRODUCT('P2'"), std::string::npos);
  // No leftover temporary beside the file.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

TEST(StepWriter, UnnormalisedDirectionIsNormalised) {
  TempDir dir;
  const std::string path = dir.File("one.step");
  StepModel model;
  model.cylinders.push_back(CylinderSolid{"V", kGeoOffset, {0, 0, 2.5}, 0.05, 2.0});
  ASSERT_TRUE(WriteStep(path, model).ok());
  auto read = ReadStep(path);
  ASSERT_TRUE(read.ok());
  ASSERT_EQ(read->shapes.size(), 1u);
  ASSERT_EQ(read->shapes[0].cylinder_faces.size(), 1u);
  const StepCylinderFace& face = read->shapes[0].cylinder_faces[0];
  EXPECT_NEAR(face.axial_max - face.axial_min, 2.0, 1e-9);
  EXPECT_NEAR(std::abs(face.direction.z()), 1.0, 1e-12);
}

TEST(StepWriter, WireframeSegmentsAndPointsRoundTrip) {
  TempDir dir;
  const std::string path = dir.File("wireframe.step");
  StepModel model;
  Wireframe w;
  w.name = "slab-edges";
  const Eigen::Vector3d a = kGeoOffset + Eigen::Vector3d(1.25, 2.5, 0.125);
  const Eigen::Vector3d b = a + Eigen::Vector3d(6.0, 0, 0);
  const Eigen::Vector3d c = b + Eigen::Vector3d(0, 2.4, 0);
  w.segments = {{a, b}, {b, c}};
  w.points = {c + Eigen::Vector3d(0, 0, 0.2)};
  model.wireframes.push_back(w);
  model.cylinders.push_back(Pipe("P9", a, {0, 1, 0}, 0.02, 1.0));
  ASSERT_TRUE(WriteStep(path, model).ok());

  auto read = ReadStep(path);
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  ASSERT_EQ(read->shapes.size(), 2u);
  const StepShape& frame = read->shapes[1];
  EXPECT_EQ(frame.name, "slab-edges");
  EXPECT_EQ(frame.solid_count, 0);
  ASSERT_EQ(frame.segments.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_LT((frame.segments[i].first - w.segments[i].first).norm(), 1e-5);
    EXPECT_LT((frame.segments[i].second - w.segments[i].second).norm(), 1e-5);
  }
  ASSERT_EQ(frame.points.size(), 1u);
  EXPECT_LT((frame.points[0] - w.points[0]).norm(), 1e-5);
}

TEST(StepWriter, ManyCylindersAllReadBack) {
  TempDir dir;
  const std::string path = dir.File("many.step");
  StepModel model;
  for (int i = 0; i < 200; ++i) {
    const double a = 0.031 * i;
    char name[16];
    std::snprintf(name, sizeof name, "P%d", i);  // GCC 12 -Wrestrict trips on "P" + to_string
    model.cylinders.push_back(Pipe(name,
                                   kGeoOffset + Eigen::Vector3d(0.5 * i, 0.25 * i, 0.01 * i),
                                   {std::cos(a), std::sin(a), 0.1}, 0.01 + 0.003 * i, 1.0 + 0.1 * i));
  }
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(WriteStep(path, model).ok());
  const auto t1 = std::chrono::steady_clock::now();
  auto read = ReadStep(path);
  const auto t2 = std::chrono::steady_clock::now();
  ASSERT_TRUE(read.ok());
  ASSERT_EQ(read->shapes.size(), 200u);
  Deviation worst;
  for (size_t i = 0; i < 200; ++i) {
    ASSERT_EQ(read->shapes[i].name, model.cylinders[i].name);
    ASSERT_EQ(read->shapes[i].cylinder_faces.size(), 1u);
    const Deviation d = Compare(model.cylinders[i], read->shapes[i].cylinder_faces[0]);
    worst.radius_rel = std::max(worst.radius_rel, d.radius_rel);
    worst.length_rel = std::max(worst.length_rel, d.length_rel);
    worst.direction_sin = std::max(worst.direction_sin, d.direction_sin);
    worst.start_abs = std::max(worst.start_abs, d.start_abs);
  }
  EXPECT_LT(worst.radius_rel, 1e-6);
  EXPECT_LT(worst.length_rel, 1e-6);
  EXPECT_LT(worst.direction_sin, 1e-6);
  EXPECT_LT(worst.start_abs, 1e-5);
  // Recorded for docs/cad-bim-output.md (never asserted).
  using ms = std::chrono::duration<double, std::milli>;
  RecordProperty("write_ms", std::to_string(ms(t1 - t0).count()));
  RecordProperty("read_ms", std::to_string(ms(t2 - t1).count()));
  char text[64];
  std::snprintf(text, sizeof text, "%.3g", worst.start_abs);
  RecordProperty("worst_start_abs_m", text);
  std::snprintf(text, sizeof text, "%.3g", worst.radius_rel);
  RecordProperty("worst_radius_rel", text);
}

TEST(StepWriter, RefusesEmptyModel) {
  TempDir dir;
  const Status s = WriteStep(dir.File("x.step"), StepModel{});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidArgument);
  EXPECT_FALSE(std::filesystem::exists(dir.File("x.step")));
}

TEST(StepWriter, RefusesBadCylindersNamingThem) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::pair<CylinderSolid, std::string>> cases = {
      {CylinderSolid{"P-nan-r", kGeoOffset, {1, 0, 0}, nan, 1.0}, "radius"},
      {CylinderSolid{"P-zero-r", kGeoOffset, {1, 0, 0}, 0.0, 1.0}, "radius"},
      {CylinderSolid{"P-neg-len", kGeoOffset, {1, 0, 0}, 0.1, -2.0}, "length"},
      {CylinderSolid{"P-zero-len", kGeoOffset, {1, 0, 0}, 0.1, 0.0}, "length"},
      {CylinderSolid{"P-inf-len", kGeoOffset, {1, 0, 0}, 0.1, INFINITY}, "length"},
      {CylinderSolid{"P-dir", kGeoOffset, {0, 0, 0}, 0.1, 1.0}, "direction"},
      {CylinderSolid{"P-nan-start", {nan, 0, 0}, {0, 0, 1}, 0.1, 1.0}, "start"},
      {CylinderSolid{"", kGeoOffset, {0, 0, 1}, 0.1, 1.0}, "name"},
  };
  TempDir dir;
  for (const auto& [cylinder, field] : cases) {
    StepModel model;
    model.cylinders = RackPipes();
    model.cylinders.push_back(cylinder);
    const Status s = WriteStep(dir.File("bad.step"), model);
    ASSERT_FALSE(s.ok()) << cylinder.name;
    EXPECT_EQ(s.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(s.error().message.find(Quoted(cylinder.name)), std::string::npos) << s.error().message;
    EXPECT_NE(s.error().message.find(field), std::string::npos) << s.error().message;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.File("bad.step")));
}

TEST(StepWriter, RefusesBadWireframes) {
  const Eigen::Vector3d p = kGeoOffset;
  StepModel empty_frame;
  empty_frame.wireframes.push_back(Wireframe{"W0", {}, {}});
  StepModel short_segment;
  short_segment.wireframes.push_back(Wireframe{"W1", {{p, p + Eigen::Vector3d(1e-9, 0, 0)}}, {}});
  StepModel nan_point;
  nan_point.wireframes.push_back(Wireframe{"W2", {}, {Eigen::Vector3d(NAN, 0, 0)}});
  for (const StepModel* m : {&empty_frame, &short_segment, &nan_point}) {
    const Status s = ValidateStepModel(*m);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(s.error().message.find(Quoted(m->wireframes[0].name)), std::string::npos);
  }
}

TEST(StepWriter, UnwritablePathIsIoErrorNamingIt) {
  TempDir dir;
  StepModel model;
  model.cylinders = RackPipes();
  const std::string path = dir.File("no-such-folder/pipes.step");
  const Status s = WriteStep(path, model);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kIoError);
  EXPECT_NE(s.error().message.find(path), std::string::npos) << s.error().message;
}

TEST(StepWriter, ExistingFileIsReplacedWhole) {
  TempDir dir;
  const std::string path = dir.File("pipes.step");
  WriteFile(path, "old content that is not STEP");
  StepModel model;
  model.cylinders = {RackPipes()[0]};
  ASSERT_TRUE(WriteStep(path, model).ok());
  auto read = ReadStep(path);
  ASSERT_TRUE(read.ok());
  EXPECT_EQ(read->shapes.size(), 1u);
}

// A millimetre file reads back in metres, and a write after it is still in
// metres (OCCT's unit factors are global; see PrimeUnitFactors).
TEST(StepReader, MillimetreFileIsConvertedAndLaterWritesStayInMetres) {
  TempDir dir;
  StepModel model;
  model.cylinders = RackPipes();
  const std::string metres = dir.File("m.step");
  ASSERT_TRUE(WriteStep(metres, model).ok());
  std::string text = ReadFile(metres);
  const std::string unit = "SI_UNIT($,.METRE.)";
  const size_t at = text.find(unit);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, unit.size(), "SI_UNIT(.MILLI.,.METRE.)");
  const std::string millimetres = dir.File("mm.step");
  WriteFile(millimetres, text);

  auto mm = ReadStep(millimetres);
  ASSERT_TRUE(mm.ok()) << mm.error().ToString();
  EXPECT_EQ(mm->file_length_unit, "millimetre");
  ASSERT_EQ(mm->shapes.size(), 3u);
  // Each product has its own unit context: only the first one was changed.
  ASSERT_EQ(mm->shapes[0].cylinder_faces.size(), 1u);
  EXPECT_NEAR(mm->shapes[0].cylinder_faces[0].radius, 0.013335e-3, 1e-15);
  EXPECT_NEAR(mm->shapes[0].cylinder_faces[0].axis_point.x(), 500.0123456789, 1e-9);
  ASSERT_EQ(mm->shapes[1].cylinder_faces.size(), 1u);
  EXPECT_NEAR(mm->shapes[1].cylinder_faces[0].radius, 0.3048, 1e-12);

  ASSERT_TRUE(WriteStep(metres, model).ok());
  auto again = ReadStep(metres);
  ASSERT_TRUE(again.ok());
  ASSERT_EQ(again->shapes.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    ASSERT_EQ(again->shapes[i].cylinder_faces.size(), 1u);
    EXPECT_LT(Compare(model.cylinders[i], again->shapes[i].cylinder_faces[0]).start_abs, 1e-5);
    EXPECT_LT(Compare(model.cylinders[i], again->shapes[i].cylinder_faces[0]).radius_rel, 1e-6);
  }
}

TEST(StepReader, MissingAndMalformedFiles) {
  TempDir dir;
  auto missing = ReadStep(dir.File("absent.step"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);

  const std::string garbage = dir.File("garbage.step");
  WriteFile(garbage, "ISO-10303-21;\nHEADER;\nthis is not a STEP file\n");
  auto bad = ReadStep(garbage);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(bad.error().message.find(garbage), std::string::npos);

  // A good file cut in half.
  const std::string good = dir.File("good.step");
  StepModel model;
  model.cylinders = RackPipes();
  ASSERT_TRUE(WriteStep(good, model).ok());
  const std::string text = ReadFile(good);
  const std::string cut = dir.File("cut.step");
  WriteFile(cut, text.substr(0, text.size() / 2));
  auto truncated = ReadStep(cut);
  if (truncated.ok()) {
    // OCCT may recover the entities before the cut; it must not invent solids.
    size_t solids = 0;
    for (const auto& shape : truncated->shapes) solids += static_cast<size_t>(shape.solid_count);
    EXPECT_LT(solids, model.cylinders.size());
  } else {
    EXPECT_EQ(truncated.error().code, ErrorCode::kInvalidData);
  }
}

}  // namespace
}  // namespace asbuilt::cad
