// Voxel grid, statistical outlier removal and the duplicate filter against
// brute-force reference implementations on small clouds.
#include <gtest/gtest.h>

#include <map>
#include <numeric>
#include <set>

#include "core/geometry/duplicate_removal.h"
#include "core/geometry/geometry_test_scenes.h"
#include "core/geometry/kdtree.h"
#include "core/geometry/statistical_outlier_removal.h"
#include "core/geometry/voxel_downsample.h"

namespace asbuilt {
namespace {

TEST(VoxelDownsample, CentroidsAndMajorityMatchBruteForce) {
  PointCloud cloud = testing::RandomBox(5000, 1.0, 21);
  cloud.labels().resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) cloud.labels()[i] = static_cast<int32_t>(i % 3 == 0);
  const double voxel = 0.1;
  std::map<std::array<int, 3>, std::vector<size_t>> cells;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud.positions()[i];
    cells[{static_cast<int>(std::floor(p.x() / voxel)), static_cast<int>(std::floor(p.y() / voxel)),
           static_cast<int>(std::floor(p.z() / voxel))}]
        .push_back(i);
  }
  auto out = VoxelDownsample(cloud, {.voxel_size = voxel});
  ASSERT_TRUE(out.ok()) << out.error().ToString();
  ASSERT_EQ(out->size(), cells.size());
  // Each output point is the centroid of exactly one brute-force cell.
  std::map<std::array<int, 3>, size_t> by_cell;
  for (size_t v = 0; v < out->size(); ++v) {
    const auto& c = out->positions()[v];
    by_cell[{static_cast<int>(std::floor(c.x() / voxel)), static_cast<int>(std::floor(c.y() / voxel)),
             static_cast<int>(std::floor(c.z() / voxel))}] = v;
  }
  for (const auto& [key, members] : cells) {
    ASSERT_TRUE(by_cell.count(key));
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int ones = 0;
    for (const size_t m : members) {
      sum += cloud.positions()[m].cast<double>();
      ones += cloud.labels()[m];
    }
    const size_t v = by_cell[key];
    EXPECT_LT((out->positions()[v].cast<double>() - sum / members.size()).norm(), 1e-5);
    const int zeros = static_cast<int>(members.size()) - ones;
    EXPECT_EQ(out->labels()[v], ones > zeros ? 1 : 0);
  }
}

TEST(VoxelDownsample, KeepsGeoreferencedMillimetres) {
  const Eigen::Vector3d origin(500000, 4000000, 100);
  PointCloud cloud(origin);
  cloud.AddGlobal(origin + Eigen::Vector3d(1.0001, 2.0002, 3.0003));
  cloud.AddGlobal(origin + Eigen::Vector3d(1.0003, 2.0004, 3.0005));
  auto out = VoxelDownsample(cloud, {.voxel_size = 0.01});
  ASSERT_TRUE(out.ok());
  ASSERT_EQ(out->size(), 1u);
  EXPECT_LT((out->GlobalPosition(0) - (origin + Eigen::Vector3d(1.0002, 2.0003, 3.0004))).norm(), 1e-4);
}

TEST(VoxelDownsample, RejectsBadSizes) {
  PointCloud cloud = testing::RandomBox(10, 1.0, 1);
  for (const double bad : {0.0, -1.0, std::nan("")}) {
    auto out = VoxelDownsample(cloud, {.voxel_size = bad});
    ASSERT_FALSE(out.ok());
    EXPECT_EQ(out.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(out.error().message.find("voxel_size"), std::string::npos);
  }
  auto tiny = VoxelDownsample(testing::RandomBox(10, 1000.0, 1), {.voxel_size = 1e-6});
  ASSERT_FALSE(tiny.ok());
  auto empty = VoxelDownsample(PointCloud(), {.voxel_size = 0.1});
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty->empty());
}

TEST(StatisticalOutlierRemoval, MatchesBruteForceAndRemovesPlantedOutliers) {
  PointCloud cloud = testing::PlaneGrid(40, 40, 0.01, 0.0005, 3);
  const size_t n_surface = cloud.size();
  testing::TestRng rng(9);
  for (int i = 0; i < 30; ++i) cloud.AddGlobal({rng.Uniform(0, 0.4), rng.Uniform(0, 0.4), rng.Uniform(0.1, 0.5)});
  const OutlierOptions opt{.k = 8, .std_ratio = 2.0};
  const KdTree tree(cloud.positions());
  auto res = FindStatisticalOutliers(cloud, tree, opt);
  ASSERT_TRUE(res.ok()) << res.error().ToString();

  // Brute force: mean distance to the 8 nearest other points.
  const auto& pts = cloud.positions();
  std::vector<double> md(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    std::vector<double> d;
    for (size_t j = 0; j < pts.size(); ++j) {
      if (j != i) d.push_back((pts[i] - pts[j]).norm());
    }
    std::partial_sort(d.begin(), d.begin() + 8, d.end());
    md[i] = std::accumulate(d.begin(), d.begin() + 8, 0.0) / 8.0;
  }
  const double mean = std::accumulate(md.begin(), md.end(), 0.0) / md.size();
  double var = 0;
  for (const double v : md) var += (v - mean) * (v - mean);
  const double thr = mean + 2.0 * std::sqrt(var / (md.size() - 1));
  EXPECT_NEAR(res->threshold, thr, 1e-6);
  std::vector<uint32_t> expected;
  for (size_t i = 0; i < md.size(); ++i) {
    if (md[i] <= thr) expected.push_back(static_cast<uint32_t>(i));
  }
  EXPECT_EQ(res->inliers, expected);
  size_t planted_removed = 0;
  for (size_t i = n_surface; i < cloud.size(); ++i) {
    planted_removed += !std::binary_search(res->inliers.begin(), res->inliers.end(), i);
  }
  EXPECT_GE(planted_removed, 27u);  // nearly every planted outlier goes
}

TEST(StatisticalOutlierRemoval, DegenerateInput) {
  PointCloud few = testing::RandomBox(5, 1.0, 1);
  auto r = RemoveStatisticalOutliers(few, {.k = 20});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kDegenerate);
  auto bad = RemoveStatisticalOutliers(few, {.k = 0});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kInvalidArgument);
}

TEST(DuplicateRemoval, MatchesGreedyBruteForce) {
  PointCloud cloud = testing::RandomBox(2000, 0.2, 5);
  testing::TestRng rng(4);
  for (int i = 0; i < 500; ++i) {  // near-copies of earlier points
    const auto p = cloud.positions()[static_cast<size_t>(rng.Uniform(0, 2000))];
    cloud.AddGlobal(p.cast<double>() + Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()) * 2e-4);
  }
  const double tol = 1e-3;
  auto res = FindNearDuplicates(cloud, {.tolerance = tol});
  ASSERT_TRUE(res.ok());
  std::vector<uint32_t> kept;
  const auto& pts = cloud.positions();
  for (uint32_t i = 0; i < pts.size(); ++i) {
    bool dup = false;
    for (const uint32_t j : kept) {
      if ((pts[i] - pts[j]).squaredNorm() <= static_cast<float>(tol * tol)) {
        dup = true;
        break;
      }
    }
    if (!dup) kept.push_back(i);
  }
  EXPECT_EQ(res->kept, kept);
  EXPECT_GE(res->removed, 400u);
}

TEST(DuplicateRemoval, DefaultToleranceFollowsSpacing) {
  PointCloud grid = testing::PlaneGrid(50, 50, 0.002, 0.0, 1);  // 2 mm pitch
  auto res = FindNearDuplicates(grid);
  ASSERT_TRUE(res.ok());
  EXPECT_EQ(res->removed, 0u);  // a dense grid is not "duplicates"
  EXPECT_NEAR(res->tolerance, 0.0002, 0.00005);
  auto bad = FindNearDuplicates(grid, {.tolerance = -1});
  ASSERT_FALSE(bad.ok());
}

}  // namespace
}  // namespace asbuilt
