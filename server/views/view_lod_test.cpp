#include "server/views/view_lod.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>

namespace asbuilt::views {
namespace {

// A flat n x n grid with `spacing` at a georeferenced origin: a floor scan.
PointCloud Floor(int n, double spacing, const Eigen::Vector3d& origin = {500000.0, 4000000.0, 100.0}) {
  PointCloud cloud(origin);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) cloud.AddGlobal(origin + Eigen::Vector3d(spacing * i, spacing * j, 0.0));
  }
  return cloud;
}

// Every finite point exactly once, each inside its tile's cell, tiles
// contiguous, parents coarser and containing their children.
void ExpectWellFormed(const PointCloud& cloud, const ViewLod& lod) {
  std::vector<int> seen(cloud.size(), 0);
  uint64_t next = 0;
  for (size_t t = 0; t < lod.tiles.size(); ++t) {
    const ViewTileRange& tile = lod.tiles[t];
    ASSERT_EQ(tile.first, next) << "tile " << t;
    ASSERT_GT(tile.count, 0u);
    next += tile.count;
    const Bounds3d cell = OctreeCellBounds(lod.cube_min, lod.cube_size, tile);
    for (uint64_t k = tile.first; k < tile.first + tile.count; ++k) {
      const uint32_t i = lod.order[k];
      ++seen[i];
      const Eigen::Vector3d p = cloud.GlobalPosition(i);
      EXPECT_TRUE((p.array() >= cell.min.array() - 1e-6).all() && (p.array() <= cell.max.array() + 1e-6).all())
          << "point " << i << " outside tile " << t;
    }
    if (t == 0) {
      EXPECT_EQ(tile.level, 0u);
      EXPECT_EQ(tile.parent, -1);
    } else {
      ASSERT_GE(tile.parent, 0);
      ASSERT_LT(static_cast<size_t>(tile.parent), t);
      const ViewTileRange& parent = lod.tiles[static_cast<size_t>(tile.parent)];
      EXPECT_LT(parent.level, tile.level);
      const uint32_t up = tile.level - parent.level;
      EXPECT_EQ(tile.x >> up, parent.x);
      EXPECT_EQ(tile.y >> up, parent.y);
      EXPECT_EQ(tile.z >> up, parent.z);
      EXPECT_GE(tile.level, lod.tiles[t - 1].level);  // by level
    }
  }
  EXPECT_EQ(next, lod.order.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_EQ(seen[i], cloud.positions()[i].allFinite() ? 1 : 0) << "point " << i;
  }
}

// At most one point per grid cell of root_cell_size / 2^l among the points of level l.
void ExpectOnePointPerCell(const PointCloud& cloud, const ViewLod& lod, uint32_t level) {
  std::set<std::tuple<int64_t, int64_t, int64_t>> cells;
  const double cell = lod.root_cell_size / std::ldexp(1.0, static_cast<int>(level));
  for (const ViewTileRange& tile : lod.tiles) {
    if (tile.level != level) continue;
    for (uint64_t k = tile.first; k < tile.first + tile.count; ++k) {
      const Eigen::Vector3d q = ((cloud.GlobalPosition(lod.order[k]) - lod.cube_min) / cell).array().floor();
      EXPECT_TRUE(cells.insert({static_cast<int64_t>(q.x()), static_cast<int64_t>(q.y()), static_cast<int64_t>(q.z())}).second)
          << "two points of level " << level << " in one cell";
    }
  }
}

TEST(ViewLod, FloorLevelZeroIsOnePointPerRootCellAndAllPointsAreKept) {
  // 400 x 400 points 1 cm apart: a 3.99 m square; 128 cells per side of 3.1 cm.
  const PointCloud cloud = Floor(400, 0.01);
  auto lod = BuildViewLod(cloud);
  ASSERT_TRUE(lod.ok()) << lod.error().ToString();
  ExpectWellFormed(cloud, *lod);
  ASSERT_EQ(lod->tiles[0].level, 0u);
  // Every one of the 128 x 128 cells the square covers holds points: level 0 has one each.
  EXPECT_EQ(lod->tiles[0].count, 128u * 128u);
  EXPECT_NEAR(lod->root_cell_size, 3.99 / 128, 1e-6);
  for (uint32_t l = 0; l + 1 < lod->level_count; ++l) ExpectOnePointPerCell(cloud, *lod, l);
  // Georeferenced bounds kept in double to well under a millimetre.
  EXPECT_NEAR(lod->bounds.min.x(), 500000.0, 1e-4);
  EXPECT_NEAR(lod->bounds.max.y(), 4000003.99, 1e-4);
  // 1 cm spacing is reached after a few levels (3.1 cm -> 1.6 cm -> 0.8 cm).
  EXPECT_LE(lod->level_count, 4u);
}

TEST(ViewLod, LevelsRefineSpacingWhateverTheDensity) {
  // A dense patch beside a sparse one: level 0 takes the same number of
  // points per area from both, so the dense patch cannot flood the root.
  PointCloud cloud(Eigen::Vector3d::Zero());
  for (int i = 0; i < 300; ++i) {
    for (int j = 0; j < 300; ++j) cloud.AddGlobal(Eigen::Vector3d(0.002 * i, 0.002 * j, 0.0));  // 0.6 m, 2 mm
  }
  for (int i = 0; i < 60; ++i) {
    for (int j = 0; j < 60; ++j) cloud.AddGlobal(Eigen::Vector3d(10.0 + 0.02 * i, 0.02 * j, 0.0));  // 1.2 m, 2 cm
  }
  auto lod = BuildViewLod(cloud);
  ASSERT_TRUE(lod.ok()) << lod.error().ToString();
  ExpectWellFormed(cloud, *lod);
  uint64_t dense = 0, sparse = 0;
  for (uint64_t k = 0; k < lod->tiles[0].count; ++k) (lod->order[k] < 90000 ? dense : sparse)++;
  // Root cells are 11.2 m / 128 = 8.75 cm: 7 x 7 cells over the dense patch, 14 x 14 over the sparse one.
  EXPECT_NEAR(static_cast<double>(dense), 49.0, 15.0);
  EXPECT_NEAR(static_cast<double>(sparse), 196.0, 30.0);
}

TEST(ViewLod, IsolatedPointsWaitForLevelTwo) {
  // A floor (dense) with 40 stray returns floating above it, each alone in
  // its cell at the coarse levels.
  PointCloud cloud = Floor(300, 0.01);
  const size_t floor_points = cloud.size();
  for (int k = 0; k < 40; ++k) {
    cloud.AddGlobal(Eigen::Vector3d(500000.0 + 0.07 * k, 4000000.0 + 0.05 * k, 101.5 + 0.03 * k));
  }
  auto lod = BuildViewLod(cloud);
  ASSERT_TRUE(lod.ok()) << lod.error().ToString();
  ExpectWellFormed(cloud, *lod);
  std::map<uint32_t, int> stray_levels;
  for (const ViewTileRange& t : lod->tiles) {
    for (uint64_t k = t.first; k < t.first + t.count; ++k) {
      if (lod->order[k] >= floor_points) ++stray_levels[t.level];
    }
  }
  ASSERT_EQ(stray_levels.size(), 1u);
  EXPECT_EQ(stray_levels.begin()->first, std::min(2u, lod->level_count - 1));
  EXPECT_EQ(stray_levels.begin()->second, 40);
  // The root still samples the floor: one point per occupied cell.
  EXPECT_EQ(lod->tiles[0].count, 128u * 128u);
  for (uint32_t l = 0; l + 1 < lod->level_count; ++l) ExpectOnePointPerCell(cloud, *lod, l);
}

TEST(ViewLod, ASparseCloudOfIsolatedPointsKeepsThemAtTheRoot) {
  PointCloud cloud(Eigen::Vector3d::Zero());
  for (int k = 0; k < 10; ++k) cloud.AddGlobal(Eigen::Vector3d(10.0 * k, 3.0 * k, 0.0));
  auto lod = BuildViewLod(cloud);
  ASSERT_TRUE(lod.ok()) << lod.error().ToString();
  ExpectWellFormed(cloud, *lod);
  ASSERT_EQ(lod->tiles.size(), 1u);
  EXPECT_EQ(lod->tiles[0].count, 10u);
}

TEST(ViewLod, NonFinitePointsAreLeftOut) {
  PointCloud cloud = Floor(50, 0.1);
  cloud.positions()[7] = Eigen::Vector3f(std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f);
  cloud.positions()[8] = Eigen::Vector3f(0.0f, std::numeric_limits<float>::infinity(), 0.0f);
  auto lod = BuildViewLod(cloud);
  ASSERT_TRUE(lod.ok()) << lod.error().ToString();
  EXPECT_EQ(lod->order.size(), cloud.size() - 2);
  ExpectWellFormed(cloud, *lod);
}

TEST(ViewLod, OnePointIsOneTile) {
  PointCloud cloud(Eigen::Vector3d(500000.0, 4000000.0, 0.0));
  cloud.AddGlobal(Eigen::Vector3d(500001.0, 4000002.0, 3.0));
  auto lod = BuildViewLod(cloud);
  ASSERT_TRUE(lod.ok()) << lod.error().ToString();
  ASSERT_EQ(lod->tiles.size(), 1u);
  EXPECT_EQ(lod->level_count, 1u);
  EXPECT_GT(lod->cube_size, 0.0);
  ExpectWellFormed(cloud, *lod);
}

TEST(ViewLod, IdenticalPointsEndInTheLastLevel) {
  PointCloud cloud(Eigen::Vector3d::Zero());
  for (int i = 0; i < 1000; ++i) cloud.AddGlobal(Eigen::Vector3d(1.0, 2.0, 3.0));
  ViewLodOptions options;
  options.max_levels = 5;
  auto lod = BuildViewLod(cloud, options);
  ASSERT_TRUE(lod.ok()) << lod.error().ToString();
  ExpectWellFormed(cloud, *lod);
  EXPECT_EQ(lod->level_count, 5u);
  ASSERT_EQ(lod->tiles.size(), 5u);
  for (int l = 0; l < 4; ++l) EXPECT_EQ(lod->tiles[static_cast<size_t>(l)].count, 1u);
  EXPECT_EQ(lod->tiles[4].count, 996u);
}

TEST(ViewLod, DeeperLevelsSplitIntoOctreeCells) {
  // A 10 m cube's surface-ish cloud: a floor and a wall, 2 cm apart.
  PointCloud cloud(Eigen::Vector3d::Zero());
  for (int i = 0; i < 500; ++i) {
    for (int j = 0; j < 500; ++j) {
      cloud.AddGlobal(Eigen::Vector3d(0.02 * i, 0.02 * j, 0.0));
      cloud.AddGlobal(Eigen::Vector3d(0.02 * i, 0.0, 0.02 * j));
    }
  }
  auto lod = BuildViewLod(cloud);
  ASSERT_TRUE(lod.ok()) << lod.error().ToString();
  ExpectWellFormed(cloud, *lod);
  std::map<uint32_t, int> tiles_per_level;
  for (const ViewTileRange& t : lod->tiles) ++tiles_per_level[t.level];
  EXPECT_EQ(tiles_per_level[0], 1);
  EXPECT_GT(tiles_per_level[1], 1);
  EXPECT_LE(tiles_per_level[1], 8);
  for (uint32_t l = 0; l + 1 < lod->level_count; ++l) ExpectOnePointPerCell(cloud, *lod, l);
}

TEST(ViewLod, RefusesEmptyAndAllNonFiniteClouds) {
  PointCloud empty;
  auto a = BuildViewLod(empty);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.error().code, ErrorCode::kDegenerate);
  PointCloud nan(Eigen::Vector3d::Zero());
  nan.AddGlobal(Eigen::Vector3d(0.0, 0.0, 0.0));
  nan.positions()[0] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  auto b = BuildViewLod(nan);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().code, ErrorCode::kDegenerate);
  EXPECT_NE(b.error().message.find("no finite point"), std::string::npos);
}

TEST(ViewLod, RefusesAbsurdOptions) {
  const PointCloud cloud = Floor(10, 0.1);
  for (auto [grid, levels] : {std::pair<uint32_t, uint32_t>{0, 4}, {100, 4}, {2048, 4}, {128, 0}, {128, 13}, {1024, 12}}) {
    ViewLodOptions options;
    options.root_grid = grid;
    options.max_levels = levels;
    auto lod = BuildViewLod(cloud, options);
    ASSERT_FALSE(lod.ok()) << grid << " " << levels;
    EXPECT_EQ(lod.error().code, ErrorCode::kInvalidArgument);
  }
}

TEST(ViewLod, CancelledProgressStops) {
  const PointCloud cloud = Floor(100, 0.01);
  const Progress cancel([](std::string_view, double) { return false; });
  auto lod = BuildViewLod(cloud, {}, cancel);
  ASSERT_FALSE(lod.ok());
  EXPECT_EQ(lod.error().code, ErrorCode::kCancelled);
}

}  // namespace
}  // namespace asbuilt::views
