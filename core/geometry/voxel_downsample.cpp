#include "core/geometry/voxel_downsample.h"

#include <algorithm>
#include <cmath>

#include "core/geometry/finite_check.h"
#include <unordered_map>
#include <vector>

namespace asbuilt {

namespace {

// 21 bits an axis, offset so negative cells are fine: +-1M voxels an axis.
constexpr int64_t kCellBias = int64_t{1} << 20;
constexpr int64_t kCellMax = (int64_t{1} << 21) - 1;

uint64_t VoxelKey(const Eigen::Vector3f& p, double inv) {
  uint64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const int64_t c = static_cast<int64_t>(std::floor(static_cast<double>(p[a]) * inv)) + kCellBias;
    key |= static_cast<uint64_t>(std::clamp<int64_t>(c, 0, kCellMax)) << (21 * a);
  }
  return key;
}

template <typename T>
T Majority(const std::vector<T>& values, std::span<const uint32_t> members) {
  std::unordered_map<T, int> counts;
  T best = values[members[0]];
  int best_count = 0;
  for (const uint32_t m : members) {
    const int c = ++counts[values[m]];
    if (c > best_count || (c == best_count && values[m] < best)) {
      best = values[m];
      best_count = c;
    }
  }
  return best;
}

}  // namespace

Result<PointCloud> VoxelDownsample(const PointCloud& cloud, const VoxelOptions& options,
                                   const Progress& progress) {
  if (!(options.voxel_size > 0.0) || !std::isfinite(options.voxel_size)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "voxel_size must be a positive length in metres, got " +
                         std::to_string(options.voxel_size));
  }
  if (Status s = RequireFinitePositions(cloud, "voxel down-sampling"); !s.ok()) return s.error();
  const Eigen::AlignedBox3f box = cloud.LocalBounds();
  if (!cloud.empty() && (box.sizes().cast<double>() / options.voxel_size).maxCoeff() > kCellMax) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "voxel_size " + std::to_string(options.voxel_size) +
                         " m is too small for the cloud's extent (more than 2M voxels an axis)");
  }
  const auto& pts = cloud.positions();
  const double inv = 1.0 / options.voxel_size;
  std::vector<std::pair<uint64_t, uint32_t>> keyed(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) keyed[i] = {VoxelKey(pts[i], inv), static_cast<uint32_t>(i)};
  if (!progress.Update("voxel_downsample", 0.2)) return MakeError(ErrorCode::kCancelled, "cancelled");
  std::sort(keyed.begin(), keyed.end());
  if (!progress.Update("voxel_downsample", 0.6)) return MakeError(ErrorCode::kCancelled, "cancelled");

  // Representative (nearest to centroid) per voxel, and the voxel members.
  std::vector<uint32_t> representative;
  std::vector<Eigen::Vector3f> centroids;
  std::vector<std::pair<size_t, size_t>> ranges;
  std::vector<uint32_t> members;
  members.reserve(pts.size());
  for (size_t b = 0; b < keyed.size();) {
    size_t e = b;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const size_t first = members.size();
    while (e < keyed.size() && keyed[e].first == keyed[b].first) {
      sum += pts[keyed[e].second].cast<double>();
      members.push_back(keyed[e].second);
      ++e;
    }
    const Eigen::Vector3f c = (sum / static_cast<double>(e - b)).cast<float>();
    uint32_t best = keyed[b].second;
    float best_d = std::numeric_limits<float>::infinity();
    for (size_t m = b; m < e; ++m) {
      const float d = (pts[keyed[m].second] - c).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = keyed[m].second;
      }
    }
    representative.push_back(best);
    centroids.push_back(c);
    ranges.emplace_back(first, members.size());
    b = e;
  }

  PointCloud out = cloud.Gather(representative);
  out.positions() = centroids;
  for (size_t v = 0; v < ranges.size(); ++v) {
    const std::span<const uint32_t> group(members.data() + ranges[v].first,
                                          ranges[v].second - ranges[v].first);
    if (cloud.has_normals()) {
      Eigen::Vector3f acc = Eigen::Vector3f::Zero();
      const Eigen::Vector3f ref = cloud.normals()[representative[v]];
      for (const uint32_t m : group) {
        const Eigen::Vector3f& nm = cloud.normals()[m];
        if (nm.allFinite()) acc += (nm.dot(ref) < 0 ? -nm : nm);  // sign-agnostic mean
      }
      if (acc.squaredNorm() > 0) out.normals()[v] = acc.normalized();
    }
    if (cloud.has_colors()) {
      uint64_t r = 0, g = 0, b = 0;
      for (const uint32_t m : group) {
        r += cloud.colors()[m].r;
        g += cloud.colors()[m].g;
        b += cloud.colors()[m].b;
      }
      const uint64_t k = group.size();
      out.colors()[v] = {static_cast<uint16_t>((r + k / 2) / k), static_cast<uint16_t>((g + k / 2) / k),
                         static_cast<uint16_t>((b + k / 2) / k)};
    }
    if (cloud.has_intensity()) {
      double s = 0;
      for (const uint32_t m : group) s += cloud.intensity()[m];
      out.intensity()[v] = static_cast<float>(s / static_cast<double>(group.size()));
    }
    if (cloud.has_labels()) out.labels()[v] = Majority(cloud.labels(), group);
    if (cloud.has_object_ids()) out.object_ids()[v] = Majority(cloud.object_ids(), group);
  }
  progress.Update("voxel_downsample", 1.0);
  return out;
}

}  // namespace asbuilt
