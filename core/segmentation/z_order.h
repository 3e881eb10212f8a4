// The Z-order (Morton) permutation of points, in parallel: the order of
// core/geometry's MortonOrder (same 63-bit codes over the points' bounds,
// equal codes by index), which computes and sorts on one thread (0.9 s of
// the 5M-point preparation's serial part).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace asbuilt {

// Morton codes of finite points quantised over their bounds (21 bits an
// axis), as MortonCodes computes them.
std::vector<uint64_t> ZOrderCodes(std::span<const Eigen::Vector3f> points, int threads);

struct ZOrder {
  std::vector<uint32_t> order;        // position j of the Z-order holds point order[j]
  std::vector<uint64_t> sorted_codes;  // codes of order[j], ascending
};

// Finite points, fewer than 2^32; threads <= 0 = all cores.
ZOrder ComputeZOrder(std::span<const Eigen::Vector3f> points, int threads);

}  // namespace asbuilt
