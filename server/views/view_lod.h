// The level-of-detail structure behind asbuilt.v1.ViewService: the points of
// a cloud split into levels of grid subsamples, each level cut into the cells
// of an octree of the level's depth (proto/asbuilt/v1/views.proto describes
// the contract a viewer relies on).
//
// Level l keeps at most one point per cell of a grid with root_grid * 2^l
// cells per side over the bounding cube, taken from the points coarser
// levels did not keep; the last level keeps every point left. So any set of
// levels 0..l is a uniform subsample at that resolution, whatever the scan
// density, and all tiles together hold every finite point exactly once.
// At levels 0 and 1 a point alone in its cell (an outlier, a mixed pixel)
// is left for level 2, so the first view shows surfaces rather than noise
// (unless every point is alone: a very sparse cloud keeps them in level 0).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"

namespace asbuilt::views {

struct ViewLodOptions {
  uint32_t root_grid = 128;  // cells per side of level 0's grid; a power of two in 2..1024
  uint32_t max_levels = 12;  // 1..12; root_grid * 2^(max_levels-1) must be at most 2^20
};

// One tile: the points of one level inside one octree cell of that level's depth.
struct ViewTileRange {
  uint32_t level = 0;
  uint32_t x = 0, y = 0, z = 0;  // the octree cell at depth `level` (0..2^level-1 each)
  int32_t parent = -1;           // nearest coarser tile whose cell contains this one; -1 for level 0
  uint64_t first = 0;            // into ViewLod::order
  uint32_t count = 0;
};

struct ViewLod {
  Eigen::Vector3d cube_min = Eigen::Vector3d::Zero();  // global (m); the cube starts at the points' minimum
  double cube_size = 0.0;                              // m; side of the bounding cube (> 0)
  Bounds3d bounds;                                     // of the finite points, global (m)
  double root_cell_size = 0.0;                         // cube_size / root_grid
  uint32_t level_count = 0;
  std::vector<ViewTileRange> tiles;  // by level, then Morton order of the cell
  std::vector<uint32_t> order;       // point indices of the cloud, tile after tile
};

// The octree cell of `tile` in a cube of side `cube_size` from `cube_min`.
Bounds3d OctreeCellBounds(const Eigen::Vector3d& cube_min, double cube_size, const ViewTileRange& tile);

// kInvalidArgument for options out of range; kDegenerate for a cloud without
// a finite point (points with a NaN/Inf coordinate are left out of every
// tile); kInvalidArgument for a cloud over 2^32 - 1 points; kCancelled when
// `progress` asks to stop.
Result<ViewLod> BuildViewLod(const PointCloud& cloud, const ViewLodOptions& options = {},
                             const Progress& progress = {});

}  // namespace asbuilt::views
