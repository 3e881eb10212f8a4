#include "core/geometry/morton_order.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/geometry/cloud_statistics.h"
#include "core/geometry/geometry_test_scenes.h"

namespace asbuilt {
namespace {

TEST(MortonOrder, SortsAllChannelsAndKeepsTheWayBack) {
  PointCloud cloud = testing::RandomBox(4000, 10.0, 13);
  cloud.labels().resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) cloud.labels()[i] = static_cast<int32_t>(i);
  const PointCloud before = cloud;
  ASSERT_TRUE(SortMorton(cloud).ok());
  ASSERT_EQ(cloud.size(), before.size());
  const auto codes = MortonCodes(cloud);
  EXPECT_TRUE(std::is_sorted(codes.begin(), codes.end()));
  std::vector<uint32_t> seen = cloud.original_index();
  std::sort(seen.begin(), seen.end());
  for (uint32_t i = 0; i < seen.size(); ++i) ASSERT_EQ(seen[i], i);  // a permutation
  for (size_t i = 0; i < cloud.size(); ++i) {
    const uint32_t o = cloud.original_index()[i];
    EXPECT_EQ(cloud.positions()[i], before.positions()[o]);
    EXPECT_EQ(cloud.labels()[i], before.labels()[o]);
  }
  // Sorting twice composes: the map still points into the file order.
  ASSERT_TRUE(SortMorton(cloud).ok());
  for (size_t i = 0; i < cloud.size(); i += 101) {
    EXPECT_EQ(cloud.positions()[i], before.positions()[cloud.original_index()[i]]);
  }
}

TEST(MortonOrder, ConsecutivePointsAreNear) {
  PointCloud cloud = testing::RandomBox(20000, 10.0, 1);
  auto mean_step = [](const PointCloud& c) {
    double s = 0;
    for (size_t i = 1; i < c.size(); ++i) s += (c.positions()[i] - c.positions()[i - 1]).norm();
    return s / static_cast<double>(c.size() - 1);
  };
  const double unsorted = mean_step(cloud);
  ASSERT_TRUE(SortMorton(cloud).ok());
  EXPECT_LT(mean_step(cloud), unsorted / 5.0);
}

TEST(CloudScale, GridSpacingAndNoise) {
  PointCloud grid = testing::PlaneGrid(150, 150, 0.005, 0.001, 2);
  const KdTree tree(grid.positions());
  auto s = EstimateCloudScale(grid, tree);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s->spacing, 0.005, 0.0006);
  EXPECT_NEAR(s->noise, 0.001, 0.00015);
  PointCloud few = testing::RandomBox(5, 1, 1);
  const KdTree few_tree(few.positions());
  auto e = EstimateCloudScale(few, few_tree);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().code, ErrorCode::kDegenerate);
}

TEST(CloudScale, RandomSurfaceSamplesAreNotUnderestimated) {
  // Poisson samples: the nearest-neighbour distance would read ~half the
  // true spacing; the density-based estimate must not.
  PointCloud cloud;
  testing::TestRng rng(6);
  for (int i = 0; i < 40000; ++i) cloud.AddGlobal({rng.Uniform(0, 2), rng.Uniform(0, 2), 0});
  const KdTree tree(cloud.positions());
  auto s = EstimateCloudScale(cloud, tree);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s->spacing, 0.01, 0.0015);  // 1/sqrt(10000 per m^2)
  EXPECT_LT(s->noise, 1e-5);
}

}  // namespace
}  // namespace asbuilt

namespace asbuilt {
namespace {

TEST(CloudScale, NoiseOnAThinPipeIsNotItsCurvature) {
  // 60 mm pipe sampled at 5 mm with 1 mm noise: a plane fit would read the
  // curvature as several mm of "noise".
  PointCloud pipe;
  testing::TestRng rng(12);
  const double r = 0.03;
  for (int i = 0; i < 30000; ++i) {
    const double t = rng.Uniform(0, 2 * M_PI), z = rng.Uniform(0, 1.5);
    const double rr = r + 0.001 * rng.Normal();
    pipe.AddGlobal({rr * std::cos(t), rr * std::sin(t), z});
  }
  const KdTree tree(pipe.positions());
  auto s = EstimateCloudScale(pipe, tree);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s->noise, 0.001, 0.0003);
}

}  // namespace
}  // namespace asbuilt
