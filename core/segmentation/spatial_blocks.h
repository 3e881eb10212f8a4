// Small, compact blocks of points for algorithms that treat a neighbourhood
// of points together (the all-points k-nearest search of neighbor_lists.h
// shares one candidate set per block). The blocks are the leaves of a linear
// octree over Morton (Z-order) codes: each is a cube of the octree holding at
// most max_block points (more only for points in one finest cell, i.e.
// coincident to 1e-6 of the extent), and a block's points are consecutive in
// Z-order. Unlike fixed runs of the Z-order, a block never straddles a jump
// of the curve, so it stays as small in space as its points allow.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace asbuilt {

struct SpatialBlocks {
  std::vector<uint32_t> order;   // point indices in Z-order (the identity for Z-ordered input)
  std::vector<uint32_t> starts;  // block b is order[starts[b], starts[b + 1]); starts.back() = points
  size_t count() const { return starts.empty() ? 0 : starts.size() - 1; }
  std::span<const uint32_t> block(size_t b) const {
    return {order.data() + starts[b], static_cast<size_t>(starts[b + 1] - starts[b])};
  }
};

// The blocks of `points` (finite; fewer than 2^32), max_block >= 1. Points
// already in Z-order (PrepareSurfaces' working copy) are not re-sorted.
// threads <= 0 = all cores (the codes and the sort); the blocks do not
// depend on it.
SpatialBlocks MakeSpatialBlocks(std::span<const Eigen::Vector3f> points, size_t max_block, int threads = 0);

}  // namespace asbuilt
