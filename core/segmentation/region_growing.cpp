#include "core/segmentation/region_growing.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/geometry/cloud_statistics.h"
#include "core/geometry/finite_check.h"
#include "core/segmentation/curvature_threshold.h"
#include "core/segmentation/seed_order.h"

namespace asbuilt {

namespace {

constexpr int32_t kUnlabelled = -1;
constexpr int32_t kUnusable = -2;  // non-finite normal or curvature

Error Invalid(const std::string& message) {
  return MakeError(ErrorCode::kInvalidArgument, "region growing: " + message);
}

// PCL compares |n_a . n_b| in float against cos(theta) computed in float
// from a float angle; doing the same keeps borderline decisions identical.
float CosineThreshold(double smoothness_deg) {
  return std::cos(static_cast<float>(smoothness_deg * std::numbers::pi / 180.0));
}

// Grows one region from `seed`; returns its size. `queue` is scratch.
uint32_t GrowOne(uint32_t seed, int32_t id, std::span<const Eigen::Vector3f> normals,
                 std::span<const float> curvature, const NeighborLists& neighbors, float cos_threshold,
                 float curvature_threshold, std::vector<int32_t>& grown, std::vector<uint32_t>& queue) {
  queue.clear();
  queue.push_back(seed);  // the initial seed spreads whatever its curvature, as in PCL
  grown[seed] = id;
  uint32_t count = 1;
  for (size_t head = 0; head < queue.size(); ++head) {
    const uint32_t current = queue[head];
    const Eigen::Vector3f normal = normals[current];
    for (const uint32_t j : neighbors.of(current)) {
      if (grown[j] != kUnlabelled) continue;
      if (std::abs(normals[j].dot(normal)) < cos_threshold) continue;
      grown[j] = id;
      ++count;
      if (!(curvature[j] > curvature_threshold)) queue.push_back(j);
    }
  }
  return count;
}

// Keeps the regions within the size bounds, largest first (ties: the one
// grown first), and gathers their points in ascending order.
void AssembleRegions(const std::vector<int32_t>& grown, const std::vector<uint32_t>& sizes,
                     const RegionGrowingOptions& options, RegionGrowingResult& result) {
  std::vector<uint32_t> kept;
  for (uint32_t id = 0; id < sizes.size(); ++id) {
    if (sizes[id] >= options.min_region_size && sizes[id] <= options.max_region_size) kept.push_back(id);
  }
  result.dropped_regions = sizes.size() - kept.size();
  std::stable_sort(kept.begin(), kept.end(), [&](uint32_t a, uint32_t b) { return sizes[a] > sizes[b]; });
  std::vector<int32_t> final_label(sizes.size(), kUnlabelled);
  result.regions.resize(kept.size());
  for (size_t r = 0; r < kept.size(); ++r) {
    final_label[kept[r]] = static_cast<int32_t>(r);
    result.regions[r].reserve(sizes[kept[r]]);
  }
  result.labels.assign(grown.size(), kUnlabelled);
  for (size_t i = 0; i < grown.size(); ++i) {
    if (grown[i] < 0) continue;
    const int32_t label = final_label[static_cast<size_t>(grown[i])];
    result.labels[i] = label;
    if (label >= 0) result.regions[static_cast<size_t>(label)].push_back(static_cast<uint32_t>(i));
  }
  result.unlabelled_points =
      static_cast<size_t>(std::count(result.labels.begin(), result.labels.end(), kUnlabelled));
}

}  // namespace

Status ValidateRegionGrowingOptions(const RegionGrowingOptions& options) {
  if (options.k < 3 || options.k > 1000) return Invalid("k must be in 3..1000, got " + std::to_string(options.k));
  if (!(options.smoothness_deg > 0.0 && options.smoothness_deg < 90.0)) {
    return Invalid("smoothness_deg must be in (0, 90) degrees, got " + std::to_string(options.smoothness_deg));
  }
  if (!(options.curvature_threshold >= 0.0 && options.curvature_threshold <= 1.0)) {
    return Invalid("curvature_threshold must be in [0, 1], got " + std::to_string(options.curvature_threshold));
  }
  if (options.min_region_size < 1) return Invalid("min_region_size must be >= 1");
  if (options.max_region_size < options.min_region_size) {
    return Invalid("max_region_size (" + std::to_string(options.max_region_size) + ") is below min_region_size (" +
                   std::to_string(options.min_region_size) + ")");
  }
  return Status::Ok();
}

Result<RegionGrowingResult> GrowRegionsFromSeeds(std::span<const Eigen::Vector3f> normals,
                                                 std::span<const float> curvature, const NeighborLists& neighbors,
                                                 std::span<const uint32_t> seed_order,
                                                 const RegionGrowingOptions& options, const Progress& progress) {
  RegionGrowingOptions checked = options;
  checked.k = std::max(neighbors.k, 3);  // lists of a tiny cloud are shorter than 3
  if (Status s = ValidateRegionGrowingOptions(checked); !s.ok()) return s.error();
  if (normals.size() != curvature.size() || normals.size() != neighbors.size()) {
    return Invalid("normals (" + std::to_string(normals.size()) + "), curvature (" +
                   std::to_string(curvature.size()) + ") and neighbour lists (" +
                   std::to_string(neighbors.size()) + ") differ in length");
  }
  const size_t n = normals.size();
  RegionGrowingResult result;
  result.curvature_threshold = options.curvature_threshold;
  std::vector<int32_t> grown(n, kUnlabelled);
  for (size_t i = 0; i < n; ++i) {
    if (!normals[i].allFinite() || !std::isfinite(curvature[i])) {
      grown[i] = kUnusable;
      ++result.invalid_points;
    }
  }
  for (const uint32_t seed : seed_order) {
    if (seed >= n || grown[seed] == kUnusable) return Invalid("seed order names an unusable or missing point");
  }

  const float cos_threshold = CosineThreshold(options.smoothness_deg);
  const auto curvature_threshold = static_cast<float>(options.curvature_threshold);
  std::vector<uint32_t> sizes;
  std::vector<uint32_t> queue;
  size_t labelled = 0;
  size_t next_report = 0;
  for (const uint32_t seed : seed_order) {
    if (grown[seed] != kUnlabelled) continue;
    const auto id = static_cast<int32_t>(sizes.size());
    sizes.push_back(GrowOne(seed, id, normals, curvature, neighbors, cos_threshold, curvature_threshold, grown, queue));
    labelled += sizes.back();
    if (labelled >= next_report) {
      if (!progress.Update("regions", static_cast<double>(labelled) / static_cast<double>(seed_order.size()))) {
        return MakeError(ErrorCode::kCancelled, "region growing cancelled");
      }
      next_report = labelled + 65536;
    }
  }
  AssembleRegions(grown, sizes, options, result);
  progress.Update("regions", 1.0);
  return result;
}

Result<RegionGrowingResult> GrowRegionsFromNeighbors(std::span<const Eigen::Vector3f> normals,
                                                     std::span<const float> curvature,
                                                     const NeighborLists& neighbors,
                                                     const RegionGrowingOptions& options,
                                                     const Progress& progress) {
  std::vector<uint8_t> usable(normals.size());
  for (size_t i = 0; i < normals.size(); ++i) usable[i] = normals[i].allFinite();
  if (curvature.size() != normals.size()) {
    return GrowRegionsFromSeeds(normals, curvature, neighbors, {}, options, progress);  // names the mismatch
  }
  const std::vector<uint32_t> order = SeedOrder(curvature, usable);
  return GrowRegionsFromSeeds(normals, curvature, neighbors, order, options, progress);
}

Result<RegionGrowingResult> GrowRegions(const PointCloud& cloud, const KdTree& tree,
                                        const RegionGrowingOptions& options, const Progress& progress) {
  if (Status s = ValidateRegionGrowingOptions(options); !s.ok()) return s.error();
  if (cloud.empty()) return MakeError(ErrorCode::kInvalidData, "region growing: the cloud is empty");
  if (!cloud.has_normals()) {
    return Invalid("the cloud has no normals (estimate them first: EstimateNormals or PrepareSurfaces)");
  }
  if (!cloud.has_curvature()) return Invalid("the cloud has normals but no curvature (EstimateNormals gives both)");
  if (Status s = RequireFinitePositions(cloud, "region growing"); !s.ok()) return s.error();
  if (cloud.normals().size() != cloud.size() || cloud.curvature().size() != cloud.size()) {
    return Invalid("normals or curvature are not one per point");
  }
  if (tree.size() != cloud.size()) return Invalid("the k-d tree was built on another cloud");

  RegionGrowingOptions resolved = options;
  if (resolved.curvature_threshold == 0.0) {
    auto scale = EstimateCloudScale(cloud, tree, {.max_samples = 20000, .threads = options.threads},
                                    progress.Sub(0.0, 0.05));
    if (!scale.ok()) {
      return MakeError(scale.error().code, "region growing: curvature threshold from the noise: " + scale.error().message);
    }
    resolved.curvature_threshold = CurvatureThresholdFromNoise(*scale, options.k);
  }
  auto lists = FindNeighborLists(cloud.positions(), tree, {.k = options.k, .threads = options.threads, .tie_rank = {}},
                                 progress.Sub(0.05, 0.8));
  if (!lists.ok()) return lists.error();
  return GrowRegionsFromNeighbors(cloud.normals(), cloud.curvature(), *lists, resolved, progress.Sub(0.8, 1.0));
}

Result<RegionGrowingResult> GrowRegions(const PointCloud& cloud, const RegionGrowingOptions& options,
                                        const Progress& progress) {
  const KdTree tree(cloud.positions());
  return GrowRegions(cloud, tree, options, progress);
}

}  // namespace asbuilt
