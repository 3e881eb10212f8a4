#include "core/segmentation/spatial_blocks.h"

#include "core/segmentation/z_order.h"

#include <algorithm>
#include <numeric>

namespace asbuilt {

namespace {

constexpr int kLevels = 21;  // bits an axis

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

SpatialBlocks MakeSpatialBlocks(std::span<const Eigen::Vector3f> points, size_t max_block, int threads) {
  SpatialBlocks blocks;
  const auto n = static_cast<uint32_t>(points.size());
  if (n == 0) {
    blocks.starts = {0};
    return blocks;
  }
  std::vector<uint64_t> codes = ZOrderCodes(points, threads);
  if (std::is_sorted(codes.begin(), codes.end())) {
    blocks.order.resize(n);
    std::iota(blocks.order.begin(), blocks.order.end(), 0u);
  } else {
    ZOrder z = ComputeZOrder(points, threads);
    blocks.order = std::move(z.order);
    codes = std::move(z.sorted_codes);
  }
  Split(codes, 0, n, 0, std::max<size_t>(max_block, 1), blocks.starts);
  blocks.starts.push_back(n);
  return blocks;
}

}  // namespace asbuilt
