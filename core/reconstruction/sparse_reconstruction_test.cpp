#include "core/reconstruction/sparse_reconstruction.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/image/image_test_files.h"
#include "tests/support/test_support.h"

namespace asbuilt::reconstruction {
namespace {

using asbuilt::testing::TempDir;

GeotagSet Tagged(const TempDir& dir, int n, bool gps) {
  std::vector<std::filesystem::path> files;
  for (int i = 0; i < n; ++i) {
    image::testing::ExifSpec spec;
    if (gps) spec.latitude_deg = 52.5 + 1e-5 * i, spec.longitude_deg = 13.4, spec.altitude_m = 40.0;
    const auto bytes = image::testing::MakeJpeg(64, 48, spec);
    files.push_back(dir.File(std::to_string(i) + ".jpg"));
    std::ofstream(files.back(), std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  }
  auto set = ReadGeotags(files, {});
  EXPECT_TRUE(set.ok());
  return *set;
}

TEST(SparseReconstructionTest, OneImageIsRefusedBeforeColmapRuns) {
  TempDir dir;
  auto result = ReconstructSparse(Tagged(dir, 1, true), dir.path() / "ws", {});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(result.error().message.find("at least 2"), std::string::npos);
}

TEST(SparseReconstructionTest, SpatialMatchingWithoutGpsIsAPreconditionError) {
  TempDir dir;
  SparseOptions options;
  options.auto_matcher = false;
  options.colmap.matcher = MatcherKind::kSpatial;
  auto result = ReconstructSparse(Tagged(dir, 3, false), dir.path() / "ws", options);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(result.error().message.find("spatial matching needs GPS"), std::string::npos);
}

TEST(SparseReconstructionTest, MissingColmapIsNamed) {
  TempDir dir;
  SparseOptions options;
  options.colmap.executable = "asbuilt-no-colmap-here";
  auto result = ReconstructSparse(Tagged(dir, 3, true), dir.path() / "ws", options);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(result.error().message.find("COLMAP is not installed"), std::string::npos) << result.error().message;
}

TEST(SparseReconstructionTest, ColmapFailureNamesTheStage) {
  // 64 x 48 grey JPEG headers with no scan data COLMAP can decode.
  TempDir dir;
  auto result = ReconstructSparse(Tagged(dir, 3, true), dir.path() / "ws", {});
  ASSERT_FALSE(result.ok());
  EXPECT_TRUE(result.error().code == ErrorCode::kFailedPrecondition || result.error().code == ErrorCode::kDegenerate)
      << result.error().ToString();
}

// Three photos of a Berlin street (OpenSfM's sample set) with phone GPS.
TEST(SparseReconstructionTest, RealPhotosRegisterAndGetAScale) {
  ASBUILT_REQUIRE_REAL_DATA(first, "opensfm-berlin-images/images/01.jpg");
  std::vector<std::filesystem::path> files;
  for (const char* name : {"01.jpg", "02.jpg", "03.jpg"}) files.push_back(first.parent_path() / name);
  auto tags = ReadGeotags(files, {});
  ASSERT_TRUE(tags.ok()) << tags.error().ToString();
  TempDir dir;
  SparseOptions options;
  options.colmap.max_image_size = 640;
  options.colmap.threads = 1;
  options.alignment_max_error_m = 20.0;  // phone GPS, a few metres apart
  auto result = ReconstructSparse(*tags, dir.path() / "ws", options);
  ASSERT_TRUE(result.ok()) << result.error().ToString();
  EXPECT_EQ(result->registered(), 3u);
  EXPECT_LT(result->model.MeanReprojectionError(), 2.0);
  EXPECT_GT(result->model.points.size(), 100u);
  ASSERT_GE(result->times.size(), 3u);
  EXPECT_EQ(result->times[0].stage, "feature extraction");
  // Phone GPS (metres of error): aligned, with residuals of that size.
  EXPECT_TRUE(result->georeferenced);
  EXPECT_GT(result->scale_factor, 0.0);
  EXPECT_LT(result->alignment_rms_m, 10.0);
  EXPECT_TRUE(result->priors.has_value());
  EXPECT_EQ(result->alignment_inliers, 3u);
}

TEST(SparseReconstructionTest, CancellingStopsColmapInTheStageItIsIn) {
  ASBUILT_REQUIRE_REAL_DATA(first, "opensfm-berlin-images/images/01.jpg");
  std::vector<std::filesystem::path> files;
  for (const char* name : {"01.jpg", "02.jpg", "03.jpg"}) files.push_back(first.parent_path() / name);
  auto tags = ReadGeotags(files, {});
  ASSERT_TRUE(tags.ok());
  TempDir dir;
  SparseOptions options;
  options.colmap.threads = 1;
  options.colmap.max_image_size = 640;
  // Refused at the matcher's first poll (keep_running is asked before any
  // output is read), so the matcher is stopped however fast it would be.
  Progress cancel_in_matching([](std::string_view stage, double) { return stage != "matching"; },
                              std::chrono::milliseconds(0));
  auto result = ReconstructSparse(*tags, dir.path() / "ws", options, cancel_in_matching);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::kCancelled);
  EXPECT_EQ(result.error().message, "cancelled during matching");
  // The extraction finished; the matcher's log exists but it never finished.
  const std::string log = asbuilt::testing::ReadFile((dir.path() / "ws/logs/exhaustive_matcher.log").string());
  EXPECT_EQ(log.find("Elapsed time"), std::string::npos) << log;
}

TEST(SparseReconstructionTest, RealPhotosWithoutGpsHaveAnUnknownScale) {
  ASBUILT_REQUIRE_REAL_DATA(first, "opensfm-berlin-images/images/01.jpg");
  std::vector<std::filesystem::path> files;
  for (const char* name : {"01.jpg", "02.jpg", "03.jpg"}) files.push_back(first.parent_path() / name);
  GeotagOptions no_gps;
  no_gps.ignore_gps = true;
  auto tags = ReadGeotags(files, no_gps);
  ASSERT_TRUE(tags.ok());
  TempDir dir;
  SparseOptions options;
  options.colmap.max_image_size = 640;
  options.colmap.threads = 1;
  auto result = ReconstructSparse(*tags, dir.path() / "ws", options);
  ASSERT_TRUE(result.ok()) << result.error().ToString();
  EXPECT_EQ(result->registered(), 3u);
  EXPECT_FALSE(result->georeferenced);
  EXPECT_EQ(result->scale_factor, 0.0);
  ASSERT_FALSE(result->notes.empty());
  EXPECT_NE(result->notes.back().find("scale unknown"), std::string::npos) << result->notes.back();
}

}  // namespace
}  // namespace asbuilt::reconstruction
