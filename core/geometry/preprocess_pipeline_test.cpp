// The preprocessing chain against the core functions run one by one, its
// progress contract (stage names, monotonic fraction, cancellation) and the
// small and broken clouds it must survive.
#include "core/geometry/preprocess_pipeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "core/geometry/geometry_test_scenes.h"
#include "core/geometry/kdtree.h"
#include "core/geometry/morton_order.h"
#include "core/geometry/voxel_downsample.h"

namespace asbuilt {
namespace {

const Eigen::Vector3d kGeoOrigin(500000.0, 4000000.0, 100.0);

// A noisy 1 m plane at a georeferenced origin, with every 10th point
// doubled (0.1 mm away) and 40 far-away outliers.
PointCloud DirtyPlane() {
  PointCloud cloud = testing::PlaneGrid(60, 60, 0.01, 0.0005, 7, kGeoOrigin);
  const size_t n = cloud.size();
  for (size_t i = 0; i < n; i += 10) {
    cloud.AddGlobal(cloud.GlobalPosition(i) + Eigen::Vector3d(1e-4, 0, 0));
  }
  testing::TestRng rng(3);
  for (int i = 0; i < 40; ++i) {
    cloud.AddGlobal(kGeoOrigin + Eigen::Vector3d(rng.Uniform(-20, 20), rng.Uniform(-20, 20), rng.Uniform(2, 10)));
  }
  return cloud;
}

struct Recorded {
  std::mutex mutex;
  std::vector<std::pair<std::string, double>> updates;
};

Progress Recording(Recorded& seen, const std::string& cancel_at = "") {
  return Progress(
      [&seen, cancel_at](std::string_view stage, double fraction) {
        std::lock_guard lock(seen.mutex);
        seen.updates.emplace_back(std::string(stage), fraction);
        return cancel_at.empty() || stage != cancel_at;
      },
      std::chrono::milliseconds(0));
}

TEST(PreprocessPipeline, CountsMatchTheStepsRunOneByOne) {
  PointCloud direct = DirtyPlane();
  PointCloud chained = direct;

  auto dup = FindNearDuplicates(direct, {});
  ASSERT_TRUE(dup.ok()) << dup.error().ToString();
  direct = direct.Gather(dup->kept);
  auto voxel = VoxelDownsample(direct, {.voxel_size = 0.02});
  ASSERT_TRUE(voxel.ok());
  const size_t after_voxel = voxel->size();
  direct = std::move(voxel.value());
  const KdTree tree(direct.positions());
  auto sor = FindStatisticalOutliers(direct, tree, {.k = 20, .std_ratio = 2.0});
  ASSERT_TRUE(sor.ok());
  direct = direct.Gather(sor->inliers);

  PreprocessOptions options;
  options.remove_duplicates = true;
  options.voxel_size = 0.02;
  options.remove_outliers = true;
  auto report = RunPreprocess(chained, options);
  ASSERT_TRUE(report.ok()) << report.error().ToString();
  ASSERT_EQ(report->steps.size(), 5u);  // finite, duplicates, voxel, outliers, measure
  EXPECT_EQ(report->steps[1].name, "duplicates");
  EXPECT_EQ(report->steps[1].points_in - report->steps[1].points_out, dup->removed);
  EXPECT_EQ(report->duplicates->removed, dup->removed);
  EXPECT_EQ(report->duplicates->tolerance, dup->tolerance);
  EXPECT_EQ(report->steps[2].points_out, after_voxel);
  EXPECT_EQ(report->outliers->outliers, sor->outliers);
  EXPECT_EQ(report->input_points, DirtyPlane().size());
  ASSERT_EQ(chained.size(), direct.size());
  EXPECT_EQ(report->output_points, chained.size());
  for (size_t i = 0; i < chained.size(); ++i) {
    ASSERT_LT((chained.GlobalPosition(i) - direct.GlobalPosition(i)).norm(), 1e-9) << i;
  }
  // 360 doubles and all 40 far outliers go; the result's scale is measured.
  EXPECT_EQ(dup->removed, 360u);
  for (size_t i = 0; i < chained.size(); ++i) ASSERT_LT(chained.GlobalPosition(i).z() - kGeoOrigin.z(), 1.0);
  ASSERT_TRUE(report->scale.has_value());
  const KdTree out_tree(direct.positions());
  auto scale = EstimateCloudScale(direct, out_tree, {});
  ASSERT_TRUE(scale.ok());
  EXPECT_DOUBLE_EQ(report->scale->spacing, scale->spacing);
  EXPECT_DOUBLE_EQ(report->scale->noise, scale->noise);
  EXPECT_GT(scale->spacing, 0.01);  // thinner than the 1 cm input grid
}

TEST(PreprocessPipeline, ProgressNamesEachStepAndNeverGoesBack) {
  PointCloud cloud = DirtyPlane();
  PreprocessOptions options;
  options.remove_duplicates = true;
  options.voxel_size = 0.015;
  options.remove_outliers = true;
  options.estimate_normals = true;
  options.morton_sort = true;
  options.threads = 2;
  Recorded seen;
  auto report = RunPreprocess(cloud, options, Recording(seen));
  ASSERT_TRUE(report.ok()) << report.error().ToString();
  std::vector<std::string> stages;
  double last = 0.0;
  for (const auto& [stage, fraction] : seen.updates) {
    if (stages.empty() || stages.back() != stage) stages.push_back(stage);
    EXPECT_GE(fraction, last) << stage;
    EXPECT_LE(fraction, 1.0);
    last = fraction;
  }
  const std::vector<std::string> expected = {"finite", "duplicates", "voxel", "outliers", "sort", "normals", "measure"};
  EXPECT_EQ(stages, expected);
  EXPECT_DOUBLE_EQ(last, 1.0);
  // The normals measured the scale; the measure step reused it.
  ASSERT_TRUE(report->normals.has_value());
  ASSERT_TRUE(report->scale.has_value());
  EXPECT_EQ(report->scale->spacing, report->normals->scale.spacing);
}

TEST(PreprocessPipeline, CancelStopsInTheStepAndSaysWhere) {
  for (const std::string stage : {"duplicates", "outliers", "normals"}) {
    PointCloud cloud = DirtyPlane();
    PreprocessOptions options;
    options.remove_duplicates = true;
    options.remove_outliers = true;
    options.estimate_normals = true;
    Recorded seen;
    auto report = RunPreprocess(cloud, options, Recording(seen, stage));
    ASSERT_FALSE(report.ok()) << stage;
    EXPECT_EQ(report.error().code, ErrorCode::kCancelled) << stage;
    EXPECT_EQ(seen.updates.back().first, stage);
  }
}

TEST(PreprocessPipeline, NonFinitePointsFailWithTheirCountUnlessDropped) {
  PointCloud cloud = testing::PlaneGrid(10, 10, 0.01, 0.0, 1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.positions()[3].x() = nan;
  cloud.positions()[50].z() = std::numeric_limits<float>::infinity();
  cloud.positions()[77].y() = nan;
  PointCloud copy = cloud;
  PreprocessOptions options;
  options.voxel_size = 0.05;
  auto refused = RunPreprocess(cloud, options);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(refused.error().message.find("3 of 100 points"), std::string::npos) << refused.error().message;
  EXPECT_NE(refused.error().message.find("point 3"), std::string::npos);

  options.drop_non_finite = true;
  auto dropped = RunPreprocess(copy, options);
  ASSERT_TRUE(dropped.ok()) << dropped.error().ToString();
  EXPECT_EQ(dropped->non_finite, 3u);
  EXPECT_EQ(dropped->steps[0].points_out, 97u);

  PointCloud all_bad = testing::PlaneGrid(2, 2, 0.01, 0.0, 1);
  for (auto& p : all_bad.positions()) p.x() = nan;
  auto none_left = RunPreprocess(all_bad, options);
  ASSERT_FALSE(none_left.ok());
  EXPECT_EQ(none_left.error().code, ErrorCode::kInvalidData);
}

TEST(PreprocessPipeline, HugeVoxelLeavesOnePointAndLaterStepsSkipWithAReason) {
  // All points on the positive side of the origin: voxels are aligned to
  // it, so one 10 km voxel holds them all.
  PointCloud cloud = testing::PlaneGrid(40, 40, 0.01, 0.0, 7, kGeoOrigin);
  PreprocessOptions options;
  options.voxel_size = 10000.0;
  options.remove_outliers = true;
  options.estimate_normals = true;  // kAuto: needs 20 points to measure the scale
  auto report = RunPreprocess(cloud, options);
  ASSERT_TRUE(report.ok()) << report.error().ToString();
  EXPECT_EQ(cloud.size(), 1u);
  ASSERT_EQ(report->steps.size(), 5u);
  EXPECT_TRUE(report->steps[2].skipped);  // outliers
  EXPECT_NE(report->steps[2].skip_reason.find("needs more than k points"), std::string::npos);
  EXPECT_TRUE(report->steps[3].skipped);  // normals
  EXPECT_FALSE(cloud.has_normals());
  EXPECT_FALSE(report->scale.has_value());
  EXPECT_FALSE(report->scale_skip_reason.empty());
  // The single point is the centroid of the whole cloud, kept in double.
  PointCloud original = testing::PlaneGrid(40, 40, 0.01, 0.0, 7, kGeoOrigin);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < original.size(); ++i) mean += original.GlobalPosition(i) - kGeoOrigin;
  mean /= static_cast<double>(original.size());
  EXPECT_LT((cloud.GlobalPosition(0) - (kGeoOrigin + mean)).norm(), 1e-3);
}

TEST(PreprocessPipeline, EmptyCloudAndBrokenOptionsAreTypedErrors) {
  PointCloud empty(kGeoOrigin);
  auto none = RunPreprocess(empty, {});
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().code, ErrorCode::kInvalidData);

  PointCloud cloud = DirtyPlane();
  PreprocessOptions tiny;
  tiny.voxel_size = 1e-9;  // more voxels than any index holds
  auto grid = RunPreprocess(cloud, tiny);
  ASSERT_FALSE(grid.ok());
  EXPECT_NE(grid.error().message.find("voxel"), std::string::npos) << grid.error().message;

  PreprocessOptions radius;
  radius.estimate_normals = true;
  radius.normals.neighborhood.mode = NeighborhoodOptions::Mode::kRadius;  // radius 0
  auto normals = RunPreprocess(cloud, radius);
  ASSERT_FALSE(normals.ok());
  EXPECT_EQ(normals.error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(normals.error().message.rfind("normals: ", 0), 0u) << normals.error().message;

  PointCloud mismatched = DirtyPlane();
  mismatched.intensity().resize(3);
  auto broken = RunPreprocess(mismatched, {});
  ASSERT_FALSE(broken.ok());
  EXPECT_EQ(broken.error().code, ErrorCode::kInternal);
}

TEST(PreprocessPipeline, MortonSortKeepsTheWayBackAndTheSameNormals) {
  const PointCloud input = DirtyPlane();
  PointCloud sorted = input;
  PreprocessOptions options;
  options.morton_sort = true;
  options.estimate_normals = true;
  options.normals.neighborhood.mode = NeighborhoodOptions::Mode::kKnn;
  ASSERT_TRUE(RunPreprocess(sorted, options).ok());
  PointCloud unsorted = input;
  options.morton_sort = false;
  ASSERT_TRUE(RunPreprocess(unsorted, options).ok());

  ASSERT_EQ(sorted.size(), input.size());
  ASSERT_TRUE(sorted.has_original_index());
  EXPECT_EQ(sorted.original_index(), [&] {
    PointCloud c = input;
    EXPECT_TRUE(SortMorton(c).ok());
    return c.original_index();
  }());
  size_t same = 0;
  for (size_t i = 0; i < sorted.size(); ++i) {
    const uint32_t j = sorted.original_index()[i];
    ASSERT_LT((sorted.GlobalPosition(i) - input.GlobalPosition(j)).norm(), 1e-9);
    const Eigen::Vector3f a = sorted.normals()[i], b = unsorted.normals()[j];
    if (!a.allFinite() || !b.allFinite()) continue;
    same += std::abs(a.dot(b)) > std::cos(1e-3);
  }
  EXPECT_GT(same, sorted.size() * 99 / 100);

  StoreOriginalIndexAsField(sorted);
  const ScalarField* field = sorted.FindField("original_index");
  ASSERT_NE(field, nullptr);
  EXPECT_EQ(field->type(), ScalarType::kUInt32);
  for (size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(field->Get(i), sorted.original_index()[i]);
  StoreOriginalIndexAsField(sorted);  // a second call adds nothing
  EXPECT_EQ(sorted.extra_fields().size(), 1u);
}

TEST(PreprocessPipeline, WorkGrowsWithTheStepsEnabled) {
  PreprocessOptions none;
  PreprocessOptions all;
  all.remove_duplicates = true;
  all.voxel_size = 0.01;
  all.remove_outliers = true;
  all.estimate_normals = true;
  all.morton_sort = true;
  EXPECT_GT(PreprocessWork(none), 0.0);
  EXPECT_GT(PreprocessWork(all), PreprocessWork(none) + 5.0);
}

}  // namespace
}  // namespace asbuilt
