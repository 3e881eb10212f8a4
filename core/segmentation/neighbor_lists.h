// The k nearest neighbours of every point, found once in parallel and kept
// flat (k slots a point), for algorithms that then visit neighbourhoods in
// an order that cannot be parallelised (region growing from sorted seeds).
// The lists do not depend on the thread count.
// 50 neighbours of 5M points take 1 GB; PCL's RegionGrowing keeps the same
// lists as one std::vector per point, which costs more.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/geometry/kdtree.h"
#include "core/segmentation/uninitialized_allocator.h"

namespace asbuilt {

struct NeighborLists {
  int k = 0;                      // slots a point: min(requested k, points)
  // Point i's k nearest (itself included) at [i * k, i * k + k), in no
  // particular order (PCA and region growing need none; the same for any
  // thread count). Not zeroed before it is filled (uninitialized_allocator.h).
  std::vector<uint32_t, UninitializedAllocator<uint32_t>> indices;
  size_t size() const { return k > 0 ? indices.size() / static_cast<size_t>(k) : 0; }
  std::span<const uint32_t> of(size_t i) const {
    return {indices.data() + i * static_cast<size_t>(k), static_cast<size_t>(k)};
  }
};

// Called for each point with its neighbours (itself included), from the worker
// thread that found them: lets a caller compute per-point statistics (PCA
// normals) from the same query instead of searching twice.
using NeighborVisitor = std::function<void(size_t point, std::span<const uint32_t> neighbors)>;

struct NeighborListOptions {
  int k = 50;        // range 1..1000; clamped to the number of points
  int threads = 0;   // 0 = all cores; the lists do not depend on it
  // Of points tied at the k-th distance (scanner grids give exact float
  // ties) those of lowest tie_rank[point] are taken when given (one entry a
  // point, distinct), else of lowest index: a reordered copy passes its
  // points' original indices and gets the original order's neighbours.
  std::span<const uint32_t> tie_rank;
};

// The k nearest of every point (by distance, then rank): exactly those of a
// k-d tree query a point (KdTree::Knn, same float distances) but for the
// choice among ties, about twice as fast. The points are cut into compact
// blocks (spatial_blocks.h) whose members share one candidate set, found
// by one radius search of `tree` a block (neighbor_lists.cpp says why that
// set holds every member's k nearest).
// `tree` must be built on `points`. kInvalidArgument for k out of range, a
// tree of another size or a tie_rank of another size, kInvalidData for no
// points or a non-finite one, kCancelled.
Result<NeighborLists> FindNeighborLists(std::span<const Eigen::Vector3f> points, const KdTree& tree,
                                        const NeighborListOptions& options,
                                        const Progress& progress = {},
                                        const NeighborVisitor& visit = {});

}  // namespace asbuilt
