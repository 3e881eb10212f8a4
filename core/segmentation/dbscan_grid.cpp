#include "core/segmentation/dbscan_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "core/common/parallel_for.h"

namespace asbuilt {

namespace {

struct KeyedPoint {
  uint64_t key;
  uint32_t index;
  bool operator<(const KeyedPoint& o) const { return key != o.key ? key < o.key : index < o.index; }
};

// Sorts in `threads` runs at once, then merges them pairwise: a 20M-point
// sort is the grid's largest serial cost otherwise.
void ParallelSort(std::vector<KeyedPoint>& items, int threads) {
  const size_t runs = static_cast<size_t>(std::max(1, threads));
  const size_t run = (items.size() + runs - 1) / runs;
  if (runs == 1 || items.size() < (size_t{1} << 16)) {
    std::sort(items.begin(), items.end());
    return;
  }
  ParallelFor(runs, 1, threads, [&](size_t begin, size_t end, int) {
    for (size_t r = begin; r < end; ++r) {
      const size_t a = std::min(items.size(), r * run), b = std::min(items.size(), (r + 1) * run);
      std::sort(items.begin() + static_cast<std::ptrdiff_t>(a), items.begin() + static_cast<std::ptrdiff_t>(b));
    }
  });
  for (size_t width = run; width < items.size(); width *= 2) {
    const size_t pairs = (items.size() + 2 * width - 1) / (2 * width);
    ParallelFor(pairs, 1, threads, [&](size_t begin, size_t end, int) {
      for (size_t p = begin; p < end; ++p) {
        const size_t a = p * 2 * width, m = std::min(items.size(), a + width), b = std::min(items.size(), a + 2 * width);
        std::inplace_merge(items.begin() + static_cast<std::ptrdiff_t>(a), items.begin() + static_cast<std::ptrdiff_t>(m),
                           items.begin() + static_cast<std::ptrdiff_t>(b));
      }
    });
  }
}

}  // namespace

Result<DbscanGrid> BuildDbscanGrid(std::span<const Eigen::Vector3f> points, double eps, int threads,
                                   const Progress& progress) {
  threads = ResolveThreadCount(threads);
  DbscanGrid grid;
  grid.cell_size = static_cast<float>(eps / std::sqrt(3.0) * (1.0 - 1e-5));
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  Eigen::Vector3f hi = -lo;
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Two spare cells below and above so neighbour offsets never wrap.
  grid.min = lo - Eigen::Vector3f::Constant(2.0f * grid.cell_size);
  const double max_cells = static_cast<double>((uint64_t{1} << kDbscanKeyBits) - 3);
  const double span_cells = static_cast<double>((hi - grid.min).maxCoeff()) / grid.cell_size;
  if (points.empty()) return grid;
  if (!(span_cells < max_cells)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "dbscan: eps " + std::to_string(eps) + " m is too small for the cloud's extent of " +
                         std::to_string((hi - lo).maxCoeff()) + " m (more than 2^21 cells an axis)");
  }
  std::vector<KeyedPoint> keyed(points.size());
  const float inv = 1.0f / grid.cell_size;
  bool ok = ParallelFor(points.size(), 1 << 16, threads, [&](size_t begin, size_t end, int) {
    for (size_t i = begin; i < end; ++i) {
      const Eigen::Vector3f c = (points[i] - grid.min) * inv;
      keyed[i] = {DbscanCellKey(static_cast<uint32_t>(c.x()), static_cast<uint32_t>(c.y()), static_cast<uint32_t>(c.z())),
                  static_cast<uint32_t>(i)};
    }
  }, progress, "dbscan grid");
  if (!ok) return MakeError(ErrorCode::kCancelled, "dbscan: cancelled");
  ParallelSort(keyed, threads);
  grid.order.resize(points.size());
  grid.sorted.resize(points.size());
  ok = ParallelFor(points.size(), 1 << 16, threads, [&](size_t begin, size_t end, int) {
    for (size_t i = begin; i < end; ++i) {
      grid.order[i] = keyed[i].index;
      grid.sorted[i] = points[keyed[i].index];
    }
  }, progress, "dbscan grid");
  if (!ok) return MakeError(ErrorCode::kCancelled, "dbscan: cancelled");
  for (size_t i = 0; i < keyed.size(); ++i) {
    if (i == 0 || keyed[i].key != keyed[i - 1].key) {
      grid.keys.push_back(keyed[i].key);
      grid.starts.push_back(static_cast<uint32_t>(i));
    }
  }
  grid.starts.push_back(static_cast<uint32_t>(points.size()));
  return grid;
}

int64_t FindDbscanCell(const DbscanGrid& grid, uint64_t key) {
  auto it = std::lower_bound(grid.keys.begin(), grid.keys.end(), key);
  if (it == grid.keys.end() || *it != key) return -1;
  return it - grid.keys.begin();
}

}  // namespace asbuilt
