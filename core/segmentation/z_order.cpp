#include "core/segmentation/z_order.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <utility>

#include "core/common/parallel_for.h"

namespace asbuilt {

namespace {

constexpr int kBits = 21;  // an axis

// Spreads the low 21 bits of v so that there are two zero bits between each.
uint64_t Spread3(uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

constexpr size_t kChunk = 1 << 16;

}  // namespace

std::vector<uint64_t> ZOrderCodes(std::span<const Eigen::Vector3f> points, int threads) {
  std::vector<uint64_t> codes(points.size());
  if (points.empty()) return codes;
  Eigen::AlignedBox3f box;
  for (const auto& p : points) box.extend(p);
  const Eigen::Vector3f extent = box.sizes().cwiseMax(1e-6f);
  const float cells = static_cast<float>((1u << kBits) - 1);
  const Eigen::Vector3f scale = Eigen::Vector3f::Constant(cells).cwiseQuotient(extent);
  ParallelFor(points.size(), kChunk, threads, [&](size_t begin, size_t end, int) {
    for (size_t i = begin; i < end; ++i) {
      const Eigen::Vector3f q = (points[i] - box.min()).cwiseProduct(scale);
      const auto qx = static_cast<uint64_t>(std::clamp(q.x(), 0.0f, cells));
      const auto qy = static_cast<uint64_t>(std::clamp(q.y(), 0.0f, cells));
      const auto qz = static_cast<uint64_t>(std::clamp(q.z(), 0.0f, cells));
      codes[i] = Spread3(qx) | Spread3(qy) << 1 | Spread3(qz) << 2;
    }
  });
  return codes;
}

ZOrder ComputeZOrder(std::span<const Eigen::Vector3f> points, int threads) {
  const std::vector<uint64_t> codes = ZOrderCodes(points, threads);
  const size_t n = codes.size();
  // (code, index) pairs are distinct, so any correct sort gives MortonOrder's
  // permutation: each thread sorts a slice, then slices are merged pairwise.
  std::vector<std::pair<uint64_t, uint32_t>> keyed(n);
  ParallelFor(n, kChunk, threads, [&](size_t begin, size_t end, int) {
    for (size_t i = begin; i < end; ++i) keyed[i] = {codes[i], static_cast<uint32_t>(i)};
  });
  const size_t slices = std::clamp<size_t>(static_cast<size_t>(ResolveThreadCount(threads)), 1, std::max<size_t>(n / kChunk, 1));
  auto bound = [&](size_t s) { return keyed.begin() + static_cast<std::ptrdiff_t>(n * s / slices); };
  ParallelFor(slices, 1, threads, [&](size_t begin, size_t end, int) {
    for (size_t s = begin; s < end; ++s) std::sort(bound(s), bound(s + 1));
  });
  for (size_t width = 1; width < slices; width *= 2) {
    const size_t merges = (slices + 2 * width - 1) / (2 * width);
    ParallelFor(merges, 1, threads, [&](size_t begin, size_t end, int) {
      for (size_t m = begin; m < end; ++m) {
        const size_t first = m * 2 * width, middle = std::min(first + width, slices);
        const size_t last = std::min(first + 2 * width, slices);
        if (middle < last) std::inplace_merge(bound(first), bound(middle), bound(last));
      }
    });
  }
  ZOrder z;
  z.order.resize(n);
  z.sorted_codes.resize(n);
  ParallelFor(n, kChunk, threads, [&](size_t begin, size_t end, int) {
    for (size_t j = begin; j < end; ++j) {
      z.sorted_codes[j] = keyed[j].first;
      z.order[j] = keyed[j].second;
    }
  });
  return z;
}

}  // namespace asbuilt
