#include "core/geometry/morton_order.h"

#include <algorithm>
#include <numeric>

namespace asbuilt {

namespace {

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

}  // namespace

std::vector<uint64_t> MortonCodes(const PointCloud& cloud) {
  std::vector<uint64_t> codes(cloud.size());
  if (cloud.empty()) return codes;
  const Eigen::AlignedBox3f box = cloud.LocalBounds();
  const Eigen::Vector3f extent = box.sizes().cwiseMax(1e-6f);
  const float cells = static_cast<float>((1u << 21) - 1);
  const Eigen::Vector3f scale = Eigen::Vector3f::Constant(cells).cwiseQuotient(extent);
  const auto& pts = cloud.positions();
  for (size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3f q = (pts[i] - box.min()).cwiseProduct(scale);
    const auto qx = static_cast<uint64_t>(std::clamp(q.x(), 0.0f, cells));
    const auto qy = static_cast<uint64_t>(std::clamp(q.y(), 0.0f, cells));
    const auto qz = static_cast<uint64_t>(std::clamp(q.z(), 0.0f, cells));
    codes[i] = Spread3(qx) | Spread3(qy) << 1 | Spread3(qz) << 2;
  }
  return codes;
}

std::vector<uint32_t> MortonOrder(const PointCloud& cloud) {
  const std::vector<uint64_t> codes = MortonCodes(cloud);
  // Sorting (code, index) pairs keeps the sort cache-friendly and stable.
  std::vector<std::pair<uint64_t, uint32_t>> keyed(codes.size());
  for (size_t i = 0; i < codes.size(); ++i) keyed[i] = {codes[i], static_cast<uint32_t>(i)};
  std::sort(keyed.begin(), keyed.end());
  std::vector<uint32_t> order(keyed.size());
  for (size_t i = 0; i < keyed.size(); ++i) order[i] = keyed[i].second;
  return order;
}

Status SortMorton(PointCloud& cloud, const Progress& progress) {
  if (cloud.size() > std::numeric_limits<uint32_t>::max()) {
    return MakeError(ErrorCode::kInvalidArgument, "cloud has more than 2^32 points");
  }
  if (!progress.Update("spatial_sort", 0.0)) return MakeError(ErrorCode::kCancelled, "cancelled");
  const std::vector<uint32_t> order = MortonOrder(cloud);
  if (!progress.Update("spatial_sort", 0.5)) return MakeError(ErrorCode::kCancelled, "cancelled");
  if (!cloud.has_original_index()) {
    cloud.original_index().resize(cloud.size());
    std::iota(cloud.original_index().begin(), cloud.original_index().end(), 0u);
  }
  cloud = cloud.Gather(order);
  progress.Update("spatial_sort", 1.0);
  return Status::Ok();
}

}  // namespace asbuilt
