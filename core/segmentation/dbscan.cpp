#include "core/segmentation/dbscan.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <string>

#include "core/common/parallel_for.h"
#include "core/segmentation/dbscan_grid.h"
#include "core/segmentation/dbscan_union_find.h"

namespace asbuilt {

namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
constexpr size_t kCellChunk = 256;

Error Cancelled() { return MakeError(ErrorCode::kCancelled, "dbscan: cancelled"); }

// Core flags in grid order: a cell of min_points points is all core (its
// points are within eps of each other); others count neighbours until
// min_points.
bool MarkCorePoints(const DbscanGrid& grid, float eps_sq, size_t min_points, int threads, const Progress& progress,
                    std::vector<uint8_t>& core) {
  core.assign(grid.order.size(), 0);
  return ParallelFor(grid.cells(), kCellChunk, threads, [&](size_t begin, size_t end, int) {
    for (size_t c = begin; c < end; ++c) {
      if (grid.end(c) - grid.begin(c) >= min_points) {
        std::fill(core.begin() + grid.begin(c), core.begin() + grid.end(c), uint8_t{1});
        continue;
      }
      for (uint32_t s = grid.begin(c); s < grid.end(c); ++s) {
        const Eigen::Vector3f p = grid.sorted[s];
        size_t count = 0;
        grid.ForNeighborCells(c, [&](size_t other) {
          for (uint32_t t = grid.begin(other); t < grid.end(other) && count < min_points; ++t) {
            count += (grid.sorted[t] - p).squaredNorm() <= eps_sq;
          }
        });
        core[s] = count >= min_points;
      }
    }
  }, progress, "dbscan core points");
}

bool AnyCorePairWithin(const DbscanGrid& grid, const std::vector<uint8_t>& core, size_t a, size_t b, float eps_sq) {
  for (uint32_t s = grid.begin(a); s < grid.end(a); ++s) {
    if (!core[s]) continue;
    for (uint32_t t = grid.begin(b); t < grid.end(b); ++t) {
      if (core[t] && (grid.sorted[t] - grid.sorted[s]).squaredNorm() <= eps_sq) return true;
    }
  }
  return false;
}

// Joins cells whose core points come within eps. Only pairs with the higher
// cell index are tested, and pairs already joined are skipped.
bool JoinCoreCells(const DbscanGrid& grid, const std::vector<uint8_t>& core, const std::vector<uint8_t>& cell_core,
                   float eps_sq, int threads, const Progress& progress, ConcurrentUnionFind& sets) {
  return ParallelFor(grid.cells(), kCellChunk, threads, [&](size_t begin, size_t end, int) {
    for (size_t c = begin; c < end; ++c) {
      if (!cell_core[c]) continue;
      grid.ForNeighborCells(c, [&](size_t other) {
        if (other <= c || !cell_core[other]) return;
        const auto a = static_cast<uint32_t>(c), b = static_cast<uint32_t>(other);
        if (sets.Same(a, b)) return;
        if (AnyCorePairWithin(grid, core, c, other, eps_sq)) sets.Union(a, b);
      });
    }
  }, progress, "dbscan merge");
}

// For every point (grid order): the cell of the core point that decides its
// cluster (its own cell for a core point; for a border point the cell of its
// nearest core point within eps, ties by lower point index), else kNone.
bool AssignPoints(const DbscanGrid& grid, const std::vector<uint8_t>& core, const std::vector<uint8_t>& cell_core,
                  float eps_sq, int threads, const Progress& progress, std::vector<uint32_t>& owner_cell) {
  owner_cell.assign(grid.order.size(), kNone);
  return ParallelFor(grid.cells(), kCellChunk, threads, [&](size_t begin, size_t end, int) {
    for (size_t c = begin; c < end; ++c) {
      for (uint32_t s = grid.begin(c); s < grid.end(c); ++s) {
        if (core[s]) {
          owner_cell[s] = static_cast<uint32_t>(c);
          continue;
        }
        const Eigen::Vector3f p = grid.sorted[s];
        float best = std::numeric_limits<float>::infinity();
        uint32_t best_index = kNone, best_cell = kNone;
        grid.ForNeighborCells(c, [&](size_t other) {
          if (!cell_core[other]) return;
          for (uint32_t t = grid.begin(other); t < grid.end(other); ++t) {
            if (!core[t]) continue;
            const float d = (grid.sorted[t] - p).squaredNorm();
            if (d > eps_sq || d > best || (d == best && grid.order[t] > best_index)) continue;
            best = d;
            best_index = grid.order[t];
            best_cell = static_cast<uint32_t>(other);
          }
        });
        owner_cell[s] = best_cell;
      }
    }
  }, progress, "dbscan border points");
}

// Clusters numbered by size (largest first, ties by lowest point index),
// small ones dropped, labels written in the input's order.
void NumberClusters(const DbscanGrid& grid, const std::vector<uint32_t>& owner_cell, const ConcurrentUnionFind& sets,
                    size_t min_cluster_size, DbscanResult& result) {
  const size_t n = grid.order.size();
  std::vector<uint64_t> size(grid.cells(), 0);
  std::vector<uint32_t> first(grid.cells(), kNone);
  std::vector<uint32_t> root_of(n, kNone);
  for (size_t s = 0; s < n; ++s) {
    if (owner_cell[s] == kNone) continue;
    const uint32_t root = sets.Find(owner_cell[s]);
    root_of[s] = root;
    ++size[root];
    first[root] = std::min(first[root], grid.order[s]);
  }
  std::vector<uint32_t> roots;
  for (uint32_t c = 0; c < grid.cells(); ++c) {
    if (size[c] == 0) continue;
    if (size[c] >= min_cluster_size) {
      roots.push_back(c);
    } else {
      ++result.dropped_clusters;
    }
  }
  std::sort(roots.begin(), roots.end(), [&](uint32_t a, uint32_t b) {
    return size[a] != size[b] ? size[a] > size[b] : first[a] < first[b];
  });
  std::vector<int32_t> label_of_root(grid.cells(), -1);
  for (size_t l = 0; l < roots.size(); ++l) {
    label_of_root[roots[l]] = static_cast<int32_t>(l);
    result.cluster_sizes.push_back(size[roots[l]]);
  }
  result.labels.assign(n, -1);
  for (size_t s = 0; s < n; ++s) {
    if (root_of[s] != kNone) result.labels[grid.order[s]] = label_of_root[root_of[s]];
  }
  result.noise_points = static_cast<uint64_t>(std::count(result.labels.begin(), result.labels.end(), -1));
}

}  // namespace

Status ValidateDbscanOptions(const DbscanOptions& o) {
  if (!(o.eps > 0.0 && o.eps <= 100.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "dbscan: eps must be in (0, 100] m, got " + std::to_string(o.eps));
  }
  if (o.min_points < 1 || o.min_points > 10000) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "dbscan: min_points must be in 1..10000, got " + std::to_string(o.min_points));
  }
  if (o.min_cluster_size < 1) return MakeError(ErrorCode::kInvalidArgument, "dbscan: min_cluster_size must be >= 1");
  return Status::Ok();
}

Result<DbscanResult> ClusterDbscan(std::span<const Eigen::Vector3f> points, const DbscanOptions& options,
                                   const Progress& progress) {
  if (Status s = ValidateDbscanOptions(options); !s.ok()) return s.error();
  if (points.size() >= std::numeric_limits<uint32_t>::max()) {
    return MakeError(ErrorCode::kInvalidData, "dbscan: 2^32 points or more are not supported");
  }
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      return MakeError(ErrorCode::kInvalidData, "dbscan: point " + std::to_string(i) + " is not finite");
    }
  }
  DbscanResult result;
  if (points.empty()) return result;
  const int threads = ResolveThreadCount(options.threads);
  auto grid = BuildDbscanGrid(points, options.eps, threads, progress.Sub(0.0, 0.2));
  if (!grid.ok()) return grid.error();
  const auto eps_sq = static_cast<float>(options.eps * options.eps);

  std::vector<uint8_t> core;
  if (!MarkCorePoints(*grid, eps_sq, options.min_points, threads, progress.Sub(0.2, 0.5), core)) return Cancelled();
  std::vector<uint8_t> cell_core(grid->cells(), 0);
  for (size_t c = 0; c < grid->cells(); ++c) {
    cell_core[c] = std::any_of(core.begin() + grid->begin(c), core.begin() + grid->end(c), [](uint8_t f) { return f; });
  }
  result.core_points = static_cast<uint64_t>(std::count(core.begin(), core.end(), uint8_t{1}));

  ConcurrentUnionFind sets(grid->cells());
  if (!JoinCoreCells(*grid, core, cell_core, eps_sq, threads, progress.Sub(0.5, 0.8), sets)) return Cancelled();
  std::vector<uint32_t> owner_cell;
  if (!AssignPoints(*grid, core, cell_core, eps_sq, threads, progress.Sub(0.8, 0.95), owner_cell)) return Cancelled();
  NumberClusters(*grid, owner_cell, sets, options.min_cluster_size, result);
  progress.Update("dbscan", 1.0);
  return result;
}

}  // namespace asbuilt
