#include "core/segmentation/spatial_blocks.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <numeric>

#include "core/geometry/geometry_test_scenes.h"
#include "core/geometry/morton_order.h"

namespace asbuilt {
namespace {

// Every point in exactly one block, blocks in order, none empty or too big.
void ExpectPartition(const SpatialBlocks& blocks, size_t points, size_t max_block) {
  std::vector<uint32_t> sorted = blocks.order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<uint32_t> all(points);
  std::iota(all.begin(), all.end(), 0u);
  EXPECT_EQ(sorted, all);
  ASSERT_EQ(blocks.starts.front(), 0u);
  ASSERT_EQ(blocks.starts.back(), points);
  for (size_t b = 0; b < blocks.count(); ++b) {
    EXPECT_GT(blocks.block(b).size(), 0u);
    EXPECT_LE(blocks.block(b).size(), max_block);
  }
}

// 10000 uniform points in the unit cube: an octree cell of side 1/8 holds
// 19.5 points on average, of side 1/4 about 156, so with at most 32 a block
// every block lies inside one cell of side 1/8 (or smaller).
TEST(SpatialBlocks, AreOctreeCellsOfAtMostMaxBlockPoints) {
  const PointCloud cloud = testing::RandomBox(10000, 1.0, 3);
  const auto& pts = cloud.positions();
  const SpatialBlocks blocks = MakeSpatialBlocks(pts, 32);
  ExpectPartition(blocks, pts.size(), 32);
  Eigen::AlignedBox3f bounds;
  for (const auto& p : pts) bounds.extend(p);
  const Eigen::Vector3f cell = bounds.sizes() / 8.0f;
  size_t points_in_blocks = 0;
  for (size_t b = 0; b < blocks.count(); ++b) {
    Eigen::AlignedBox3f box;
    for (const uint32_t i : blocks.block(b)) box.extend(pts[i]);
    // Inside one cell of the 8 x 8 x 8 grid over the bounds.
    const Eigen::Vector3f lo = (box.min() - bounds.min()).cwiseQuotient(cell);
    const Eigen::Vector3f hi = (box.max() - bounds.min()).cwiseQuotient(cell);
    for (int a = 0; a < 3; ++a) EXPECT_EQ(std::floor(lo[a]), std::min(std::floor(hi[a]), 7.0f)) << "block " << b;
    points_in_blocks += blocks.block(b).size();
  }
  EXPECT_EQ(points_in_blocks, pts.size());
  EXPECT_GT(static_cast<double>(pts.size()) / static_cast<double>(blocks.count()), 8.0);  // not splintered
}

// Points already in Z-order keep their order; shuffled ones get it back.
TEST(SpatialBlocks, OrderIsTheZOrder) {
  PointCloud cloud = testing::RandomBox(5000, 2.0, 5);
  const std::vector<uint32_t> z = MortonOrder(cloud);
  const SpatialBlocks shuffled = MakeSpatialBlocks(cloud.positions(), 16);
  EXPECT_EQ(shuffled.order, z);
  ASSERT_TRUE(SortMorton(cloud).ok());
  const SpatialBlocks sorted = MakeSpatialBlocks(cloud.positions(), 16);
  std::vector<uint32_t> identity(cloud.size());
  std::iota(identity.begin(), identity.end(), 0u);
  EXPECT_EQ(sorted.order, identity);
  EXPECT_EQ(sorted.starts, shuffled.starts);
}

// Coincident points share the finest cell: cut into runs of max_block.
TEST(SpatialBlocks, CoincidentPointsAreCutIntoRuns) {
  std::vector<Eigen::Vector3f> pts(100, Eigen::Vector3f(1, 2, 3));
  pts.push_back({5, 5, 5});
  const SpatialBlocks blocks = MakeSpatialBlocks(pts, 32);
  ExpectPartition(blocks, pts.size(), 32);
  EXPECT_EQ(blocks.count(), 5u);  // 32 + 32 + 32 + 4 coincident, then the lone point
  const SpatialBlocks one = MakeSpatialBlocks(std::span<const Eigen::Vector3f>(pts.data(), 1), 32);
  ExpectPartition(one, 1, 32);
  const SpatialBlocks none = MakeSpatialBlocks({}, 32);
  EXPECT_EQ(none.count(), 0u);
}

}  // namespace
}  // namespace asbuilt
