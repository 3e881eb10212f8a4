#include "core/segmentation/spatial_blocks.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <numeric>

namespace asbuilt {

namespace {

constexpr int kLevels = 21;  // bits an axis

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

// Morton codes over the points' bounds, quantised as core/geometry's
// MortonCodes does, so its order is already sorted here.
std::vector<uint64_t> Codes(std::span<const Eigen::Vector3f> points) {
  Eigen::AlignedBox3f box;
  for (const auto& p : points) box.extend(p);
  const Eigen::Vector3f extent = box.sizes().cwiseMax(1e-6f);
  const float cells = static_cast<float>((1u << kLevels) - 1);
  const Eigen::Vector3f scale = Eigen::Vector3f::Constant(cells).cwiseQuotient(extent);
  std::vector<uint64_t> codes(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f q = (points[i] - box.min()).cwiseProduct(scale);
    const auto qx = static_cast<uint64_t>(std::clamp(q.x(), 0.0f, cells));
    const auto qy = static_cast<uint64_t>(std::clamp(q.y(), 0.0f, cells));
    const auto qz = static_cast<uint64_t>(std::clamp(q.z(), 0.0f, cells));
    codes[i] = Spread3(qx) | Spread3(qy) << 1 | Spread3(qz) << 2;
  }
  return codes;
}

// Splits the sorted codes [begin, end) of one octree cell (the cell at
// `level`, 0 = the whole box) into its children until each holds at most
// max_block points; appends the leaf starts in order. The recursion is at
// most kLevels deep.
void Split(const std::vector<uint64_t>& sorted, uint32_t begin, uint32_t end, int level, size_t max_block,
           std::vector<uint32_t>& starts) {
  if (end - begin <= max_block) {
    starts.push_back(begin);
    return;
  }
  if (level == kLevels) {  // one finest cell: coincident points, cut in runs
    for (uint32_t b = begin; b < end; b += static_cast<uint32_t>(max_block)) starts.push_back(b);
    return;
  }
  const int shift = 3 * (kLevels - 1 - level);  // codes >> shift name the child cell
  for (uint32_t child_begin = begin; child_begin < end;) {
    const uint64_t child = sorted[child_begin] >> shift;
    const auto child_end = static_cast<uint32_t>(
        std::partition_point(sorted.begin() + child_begin, sorted.begin() + end,
                             [&](uint64_t code) { return (code >> shift) == child; }) -
        sorted.begin());
    Split(sorted, child_begin, child_end, level + 1, max_block, starts);
    child_begin = child_end;
  }
}

}  // namespace

SpatialBlocks MakeSpatialBlocks(std::span<const Eigen::Vector3f> points, size_t max_block) {
  SpatialBlocks blocks;
  const auto n = static_cast<uint32_t>(points.size());
  blocks.order.resize(n);
  std::iota(blocks.order.begin(), blocks.order.end(), 0u);
  if (n == 0) {
    blocks.starts = {0};
    return blocks;
  }
  std::vector<uint64_t> codes = Codes(points);
  if (!std::is_sorted(codes.begin(), codes.end())) {
    std::vector<std::pair<uint64_t, uint32_t>> keyed(n);
    for (uint32_t i = 0; i < n; ++i) keyed[i] = {codes[i], i};
    std::sort(keyed.begin(), keyed.end());
    for (uint32_t i = 0; i < n; ++i) {
      codes[i] = keyed[i].first;
      blocks.order[i] = keyed[i].second;
    }
  }
  Split(codes, 0, n, 0, std::max<size_t>(max_block, 1), blocks.starts);
  blocks.starts.push_back(n);
  return blocks;
}

}  // namespace asbuilt
