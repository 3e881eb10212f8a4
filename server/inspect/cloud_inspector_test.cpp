#include "server/inspect/cloud_inspector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "asbuilt/v1/datasets.pb.h"
#include "core/io/cloud_io.h"
#include "server/inspect/dataset_inspector.h"
#include "server/inspect/inspect_test_util.h"
#include "tests/support/test_clouds.h"
#include "tests/support/test_support.h"

namespace asbuilt::inspect {
namespace {

using ::asbuilt::testing::TempDir;
using ::asbuilt::testing::WriteFile;

bool Has(const v1::PointCloudMetadata& m, const std::string& name) {
  return std::find(m.attribute_names().begin(), m.attribute_names().end(), name) !=
         m.attribute_names().end();
}

void ExpectBoundsNear(const v1::Bounds& got, const Bounds3d& want, double tolerance) {
  EXPECT_NEAR(got.min().x(), want.min.x(), tolerance);
  EXPECT_NEAR(got.min().y(), want.min.y(), tolerance);
  EXPECT_NEAR(got.min().z(), want.min.z(), tolerance);
  EXPECT_NEAR(got.max().x(), want.max.x(), tolerance);
  EXPECT_NEAR(got.max().y(), want.max.y(), tolerance);
  EXPECT_NEAR(got.max().z(), want.max.z(), tolerance);
}

// Bounds of the generated points in double, before any file rounding.
Bounds3d TrueBounds(const PointCloud& cloud) {
  Bounds3d b;
  for (size_t i = 0; i < cloud.size(); ++i) b.Extend(cloud.GlobalPosition(i));
  return b;
}

TEST(InspectPointCloud, GeoreferencedPlyKeepsBoundsToOneMillimetreAndListsChannels) {
  TempDir dir;
  const PointCloud cloud = io::testing::MakeTestCloud(3000);  // x ~ 500000, y ~ 4000000
  const std::string path = dir.File("scan.ply");
  ASSERT_TRUE(io::WritePointCloud(path, cloud).ok());
  auto m = InspectDataset(storage::DatasetKind::kPointCloud, path);
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  EXPECT_EQ(m->format(), "ply");
  const auto& pc = m->point_cloud();
  EXPECT_EQ(pc.point_count(), 3000u);
  ExpectBoundsNear(pc.bounds(), TrueBounds(cloud), 1e-3);
  EXPECT_GT(pc.bounds().min().x(), 499999.0);
  EXPECT_GT(pc.bounds().min().y(), 3999999.0);
  for (const char* name : {"normal", "curvature", "rgb", "intensity", "label", "object_id",
                           "alpha", "quality", "gps_time", "ring", "flags"}) {
    EXPECT_TRUE(Has(pc, name)) << name;
  }
  EXPECT_FALSE(Has(pc, "x"));
  EXPECT_EQ(pc.crs(), "EPSG:32633");
  EXPECT_TRUE(pc.georeferenced());
  EXPECT_GT(pc.mean_spacing(), 0.0);
}

TEST(InspectPointCloud, LasReportsItsCrsBoundsAndLasChannels) {
  TempDir dir;
  const PointCloud cloud = io::testing::MakeTestCloud(2000);
  const std::string path = dir.File("scan.las");
  ASSERT_TRUE(io::WritePointCloud(path, cloud).ok());
  auto m = InspectDataset(storage::DatasetKind::kPointCloud, path);
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  EXPECT_EQ(m->format(), "las");
  const auto& pc = m->point_cloud();
  EXPECT_EQ(pc.point_count(), 2000u);
  ExpectBoundsNear(pc.bounds(), TrueBounds(cloud), 1e-3);
  EXPECT_TRUE(Has(pc, "rgb"));
  EXPECT_TRUE(Has(pc, "intensity"));
  EXPECT_TRUE(Has(pc, "label"));
  EXPECT_EQ(pc.crs(), "EPSG:32633");
  EXPECT_TRUE(pc.georeferenced());
}

TEST(InspectPointCloud, LocalCloudWithoutCrsIsNotGeoreferencedButFarOneIs) {
  TempDir dir;
  const std::string local = dir.File("local.ply");
  ASSERT_TRUE(io::WritePointCloud(local, testing::MakeGridCloud(30, 0.1, {1.0, 2.0, 3.0})).ok());
  auto m = InspectDataset(storage::DatasetKind::kPointCloud, local);
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  EXPECT_FALSE(m->point_cloud().georeferenced());
  EXPECT_EQ(m->point_cloud().crs(), "");
  EXPECT_TRUE(m->point_cloud().attribute_names().empty());

  const std::string far = dir.File("far.ply");
  ASSERT_TRUE(io::WritePointCloud(far, testing::MakeGridCloud(30, 0.1, {350000.0, 5600000.0, 40.0})).ok());
  auto g = InspectDataset(storage::DatasetKind::kPointCloud, far);
  ASSERT_TRUE(g.ok()) << g.error().ToString();
  EXPECT_TRUE(g->point_cloud().georeferenced());
  EXPECT_EQ(g->point_cloud().crs(), "");
}

// 10 000 points of a 5 cm grid: the spacing comes back within 20 %.
TEST(InspectPointCloud, SpacingOfTenThousandPointGridWithinTwentyPercent) {
  TempDir dir;
  const PointCloud grid = testing::MakeGridCloud(100, 0.05, {500000.0, 4000000.0, 120.0});
  for (const char* name : {"grid.ply", "grid.las"}) {
    const std::string path = dir.File(name);
    ASSERT_TRUE(io::WritePointCloud(path, grid).ok());
    auto m = InspectDataset(storage::DatasetKind::kPointCloud, path);
    ASSERT_TRUE(m.ok()) << m.error().ToString();
    EXPECT_EQ(m->point_cloud().point_count(), 10000u);
    EXPECT_NEAR(m->point_cloud().mean_spacing(), 0.05, 0.2 * 0.05) << name;
  }
}

// Above the sample cap the estimate runs on a random subset and is scaled
// back: the same grid measured on 2 % of its points gives the same pitch.
TEST(EstimateSampledSpacing, RandomSubsampleIsScaledBackToTheFullDensity) {
  const PointCloud grid = testing::MakeGridCloud(300, 0.02, {0.0, 0.0, 0.0});
  auto full = EstimateSampledSpacing(grid, grid.size());
  auto thinned = EstimateSampledSpacing(grid, 2000);
  ASSERT_TRUE(full.ok() && thinned.ok());
  EXPECT_NEAR(*full, 0.02, 0.2 * 0.02);
  EXPECT_NEAR(*thinned, 0.02, 0.2 * 0.02);
  // Deterministic: the same file gives the same metadata.
  auto again = EstimateSampledSpacing(grid, 2000);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again, *thinned);
}

TEST(EstimateSampledSpacing, TooFewOrCoincidentPointsAreNotMeasured) {
  PointCloud few;
  for (int i = 0; i < 10; ++i) few.AddGlobal(Eigen::Vector3d(i, 0, 0));
  auto a = EstimateSampledSpacing(few);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(*a, 0.0);
  PointCloud same;
  for (int i = 0; i < 100; ++i) same.AddGlobal(Eigen::Vector3d(1, 2, 3));
  auto b = EstimateSampledSpacing(same);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(*b, 0.0);
  auto bad = EstimateSampledSpacing(few, 5);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kInvalidArgument);
}

TEST(InspectPointCloud, TextCloudIsReportedAsXyz) {
  TempDir dir;
  std::string text;
  for (int i = 0; i < 50; ++i) {
    text += std::to_string(500000.0 + 0.1 * i) + " " + std::to_string(4000000.0 + 0.01 * i) + " 12.5\n";
  }
  const std::string path = dir.File("blob");  // uploaded blobs have no extension
  WriteFile(path, text);
  auto m = InspectDataset(storage::DatasetKind::kPointCloud, path);
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  EXPECT_EQ(m->format(), "xyz");
  EXPECT_EQ(m->point_cloud().point_count(), 50u);
  EXPECT_NEAR(m->point_cloud().bounds().max().x(), 500004.9, 1e-3);
  EXPECT_NEAR(m->point_cloud().bounds().min().y(), 4000000.0, 1e-3);
}

TEST(InspectPointCloud, WrongKindSaysWhatTheFileLooksLike) {
  TempDir dir;
  const std::string ifc = dir.File("model");
  WriteFile(ifc, "ISO-10303-21;\nHEADER;\nFILE_SCHEMA(('IFC4'));\nENDSEC;\nDATA;\nENDSEC;\nEND-ISO-10303-21;\n");
  auto a = InspectDataset(storage::DatasetKind::kPointCloud, ifc);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(a.error().message.find(ifc), std::string::npos);
  EXPECT_NE(a.error().message.find("looks like an IFC/STEP-21 model, not a point cloud"), std::string::npos)
      << a.error().message;

  const std::string zip = dir.File("images");
  WriteFile(zip, std::string("PK\x05\x06", 4) + std::string(18, '\0'));
  auto b = InspectDataset(storage::DatasetKind::kPointCloud, zip);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("looks like a zip archive"), std::string::npos) << b.error().message;
}

TEST(InspectPointCloud, EmptyTruncatedMissingAndCancelled) {
  TempDir dir;
  const std::string empty = dir.File("empty");
  WriteFile(empty, "");
  auto e = InspectDataset(storage::DatasetKind::kPointCloud, empty);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(e.error().message.find("empty"), std::string::npos);

  const std::string full = dir.File("full.ply");
  ASSERT_TRUE(io::WritePointCloud(full, testing::MakeGridCloud(40, 0.1, {0, 0, 0})).ok());
  const std::string bytes = ::asbuilt::testing::ReadFile(full);
  const std::string cut = dir.File("cut");
  WriteFile(cut, bytes.substr(0, bytes.size() / 2));
  auto t = InspectDataset(storage::DatasetKind::kPointCloud, cut);
  ASSERT_FALSE(t.ok());
  io::testing::ExpectFileError(t.error(), cut, ErrorCode::kInvalidData);

  auto missing = InspectDataset(storage::DatasetKind::kPointCloud, dir.File("nope"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);

  const Progress cancel([](std::string_view, double) { return false; });
  auto c = InspectDataset(storage::DatasetKind::kPointCloud, full, cancel);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, ErrorCode::kCancelled);
}

TEST(InspectPointCloud, LazIsUnsupportedWithAHint) {
  TempDir dir;
  const std::string path = dir.File("scan.las");
  ASSERT_TRUE(io::WritePointCloud(path, testing::MakeGridCloud(10, 0.1, {0, 0, 0})).ok());
  std::string bytes = ::asbuilt::testing::ReadFile(path);
  bytes[104] = static_cast<char>(static_cast<unsigned char>(bytes[104]) | 0x80);  // LASzip bit
  const std::string laz = dir.File("scan.laz");
  WriteFile(laz, bytes);
  auto m = InspectDataset(storage::DatasetKind::kPointCloud, laz);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kUnsupportedFormat) << m.error().message;
}

TEST(MediaTypeForFormat, CommonTypesAndOctetStreamOtherwise) {
  EXPECT_EQ(MediaTypeForFormat("ply"), "application/x-ply");
  EXPECT_EQ(MediaTypeForFormat("las"), "application/vnd.las");
  EXPECT_EQ(MediaTypeForFormat("pcd"), "application/x-pcd");
  EXPECT_EQ(MediaTypeForFormat("xyz"), "text/plain");
  EXPECT_EQ(MediaTypeForFormat("tar"), "application/x-tar");
  EXPECT_EQ(MediaTypeForFormat("tgz"), "application/gzip");
  EXPECT_EQ(MediaTypeForFormat("zip"), "application/zip");
  EXPECT_EQ(MediaTypeForFormat("ifc"), "application/x-step");
  EXPECT_EQ(MediaTypeForFormat("json"), "application/json");
  EXPECT_EQ(MediaTypeForFormat("csv"), "text/csv");
  EXPECT_EQ(MediaTypeForFormat(""), "application/octet-stream");
  EXPECT_EQ(MediaTypeForFormat("PLY"), "application/octet-stream");
  EXPECT_EQ(MediaTypeForFormat("exe"), "application/octet-stream");
}

}  // namespace
}  // namespace asbuilt::inspect
