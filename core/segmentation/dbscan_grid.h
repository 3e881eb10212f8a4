// The cell grid of the parallel DBSCAN (dbscan.h): points bucketed into
// cubes of side eps / sqrt(3), so that any two points of one cell are within
// eps of each other (a cell holding min_points points is all core points)
// and a point's eps-neighbours lie in the 5 x 5 x 5 cells at most two steps
// away (the side is a hair under eps / sqrt(3) so float rounding cannot
// break the first property; the 8 outermost corner cells are kept for it). Cells are kept
// sorted by key, with their points consecutive, so a cell is found by
// binary search and no hash table is needed.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "core/common/error.h"
#include "core/common/progress.h"

namespace asbuilt {

struct DbscanGrid {
  float cell_size = 0.0f;
  Eigen::Vector3f min = Eigen::Vector3f::Zero();  // corner of cell (0, 0, 0)
  std::vector<uint32_t> order;          // point indices, grouped by cell (ascending index within a cell)
  std::vector<Eigen::Vector3f> sorted;  // points[order[i]]: the cells' points contiguous in memory
  std::vector<uint64_t> keys;           // key of each cell, ascending, unique
  std::vector<uint32_t> starts;         // cell c holds order[starts[c], starts[c + 1])

  size_t cells() const { return keys.size(); }
  uint32_t begin(size_t c) const { return starts[c]; }
  uint32_t end(size_t c) const { return starts[c + 1]; }
  // Calls visit(cell) for every non-empty cell that may hold eps-neighbours
  // of points of cell c (c itself included), in ascending cell order.
  template <typename Visit>
  void ForNeighborCells(size_t c, Visit&& visit) const;
};

// Bits of a cell coordinate in a key: 2^21 cells an axis.
inline constexpr int kDbscanKeyBits = 21;

inline uint64_t DbscanCellKey(uint32_t x, uint32_t y, uint32_t z) {
  return (static_cast<uint64_t>(x) << (2 * kDbscanKeyBits)) | (static_cast<uint64_t>(y) << kDbscanKeyBits) | z;
}

// The grid of finite `points` for radius eps > 0. kInvalidArgument when the
// extent spans more than 2^21 - 4 cells an axis (eps too small for the
// cloud); kCancelled.
Result<DbscanGrid> BuildDbscanGrid(std::span<const Eigen::Vector3f> points, double eps, int threads,
                                   const Progress& progress = {});

// Index of the cell with `key`, or -1.
int64_t FindDbscanCell(const DbscanGrid& grid, uint64_t key);

template <typename Visit>
void DbscanGrid::ForNeighborCells(size_t c, Visit&& visit) const {
  constexpr uint64_t kMask = (uint64_t{1} << kDbscanKeyBits) - 1;
  const uint64_t key = keys[c];
  const int64_t x = static_cast<int64_t>(key >> (2 * kDbscanKeyBits));
  const int64_t y = static_cast<int64_t>((key >> kDbscanKeyBits) & kMask);
  const int64_t z = static_cast<int64_t>(key & kMask);
  for (int dx = -2; dx <= 2; ++dx) {
    for (int dy = -2; dy <= 2; ++dy) {
      constexpr int dz_max = 2;
      // Keys of one (x, y) column are consecutive in z: one search, then a scan.
      const uint64_t first = DbscanCellKey(static_cast<uint32_t>(x + dx), static_cast<uint32_t>(y + dy),
                                           static_cast<uint32_t>(z - dz_max));
      const uint64_t last = first + static_cast<uint64_t>(2 * dz_max);
      auto it = std::lower_bound(keys.begin(), keys.end(), first);
      for (; it != keys.end() && *it <= last; ++it) visit(static_cast<size_t>(it - keys.begin()));
    }
  }
}

}  // namespace asbuilt
