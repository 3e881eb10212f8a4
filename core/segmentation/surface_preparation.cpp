#include "core/segmentation/surface_preparation.h"

#include <atomic>
#include <cmath>
#include <limits>

#include "core/geometry/finite_check.h"
#include "core/geometry/local_pca.h"
#include "core/segmentation/curvature_threshold.h"
#include "core/segmentation/neighbor_lists.h"

namespace asbuilt {

namespace {

// The orientation EstimateNormals gives without a viewpoint.
Eigen::Vector3f OrientUp(const Eigen::Vector3f& n) {
  constexpr float kEps = 1e-4f;
  for (int axis : {2, 0, 1}) {
    if (std::abs(n[axis]) > kEps) return n[axis] < 0 ? Eigen::Vector3f(-n) : n;
  }
  return n;
}

}  // namespace

Result<SurfacePreparation> PrepareSurfaces(PointCloud& cloud, const KdTree& tree,
                                           const SurfacePreparationOptions& options, const Progress& progress) {
  const RegionGrowingOptions& rg = options.regions;
  if (Status s = ValidateRegionGrowingOptions(rg); !s.ok()) return s.error();
  if (cloud.empty()) return MakeError(ErrorCode::kInvalidData, "surface preparation: the cloud is empty");
  if (Status s = RequireFinitePositions(cloud, "surface preparation"); !s.ok()) return s.error();
  if (tree.size() != cloud.size()) {
    return MakeError(ErrorCode::kInvalidArgument, "surface preparation: the k-d tree was built on another cloud");
  }
  SurfacePreparation out;
  auto scale = EstimateCloudScale(cloud, tree, {.max_samples = 20000, .threads = rg.threads}, progress.Sub(0.0, 0.05));
  if (!scale.ok()) {
    return MakeError(scale.error().code, "surface preparation: measuring spacing and noise: " + scale.error().message);
  }
  out.scale = *scale;

  const auto& pts = cloud.positions();
  cloud.normals().resize(cloud.size());
  cloud.curvature().resize(cloud.size());
  std::optional<Eigen::Vector3f> viewpoint;
  if (options.viewpoint) viewpoint = cloud.LocalFromGlobal(*options.viewpoint);
  std::atomic<size_t> invalid{0};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Runs on the worker that found point i's neighbours: one search serves
  // both the normal and the region growing.
  auto estimate_normal = [&](size_t i, std::span<const uint32_t> neighbors) {
    const LocalPca pca = ComputeLocalPca(pts, neighbors, pts[i]);
    if (!pca.valid) {
      cloud.normals()[i] = Eigen::Vector3f::Constant(nan);
      cloud.curvature()[i] = nan;
      invalid.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    Eigen::Vector3f normal = pca.normal;
    if (viewpoint) {
      if (normal.dot(*viewpoint - pts[i]) < 0.0f) normal = -normal;
    } else {
      normal = OrientUp(normal);
    }
    cloud.normals()[i] = normal;
    cloud.curvature()[i] = pca.curvature;
  };
  auto lists = FindNeighborLists(pts, tree, {.k = rg.k, .threads = rg.threads}, progress.Sub(0.05, 0.85),
                                 estimate_normal);
  if (!lists.ok()) return lists.error();
  out.invalid_normals = invalid.load();

  RegionGrowingOptions resolved = rg;
  if (resolved.curvature_threshold == 0.0) resolved.curvature_threshold = CurvatureThresholdFromNoise(out.scale, rg.k);
  auto regions = GrowRegionsFromNeighbors(cloud.normals(), cloud.curvature(), *lists, resolved, progress.Sub(0.85, 1.0));
  if (!regions.ok()) return regions.error();
  out.regions = std::move(*regions);
  return out;
}

}  // namespace asbuilt
