#include "core/segmentation/surface_preparation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "core/common/parallel_for.h"
#include "core/geometry/finite_check.h"
#include "core/geometry/kdtree.h"
#include "core/segmentation/curvature_threshold.h"
#include "core/segmentation/neighbor_lists.h"
#include "core/geometry/local_pca.h"
#include "core/segmentation/seed_order.h"
#include "core/segmentation/z_order.h"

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

// PCA normals and curvature of the Z-ordered copy `work`, one k-nearest
// search a point, kept as neighbour lists for the growth.
Result<NeighborLists> NormalsAndNeighbors(const PointCloud& work, const KdTree& tree,
                                          const std::vector<uint32_t>* order, const SurfacePreparationOptions& options,
                                          std::vector<Eigen::Vector3f>& normals, std::vector<float>& curvature,
                                          size_t& invalid_count, const Progress& progress) {
  const auto& pts = work.positions();
  normals.resize(pts.size());
  curvature.resize(pts.size());
  std::optional<Eigen::Vector3f> viewpoint;
  if (options.viewpoint) viewpoint = work.LocalFromGlobal(*options.viewpoint);
  std::atomic<size_t> invalid{0};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  auto estimate_normal = [&](size_t i, std::span<const uint32_t> neighbors) {
    const LocalPca pca = ComputeLocalPca(pts, neighbors, pts[i]);
    if (!pca.valid) {
      normals[i] = Eigen::Vector3f::Constant(nan);
      curvature[i] = nan;
      invalid.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    Eigen::Vector3f normal = pca.normal;
    if (viewpoint) {
      if (normal.dot(*viewpoint - pts[i]) < 0.0f) normal = -normal;
    } else {
      normal = OrientUp(normal);
    }
    normals[i] = normal;
    curvature[i] = pca.curvature;
  };
  // Equal distances by cloud index: the lists (and so the normals) are the
  // cloud order's.
  NeighborListOptions list_options;
  list_options.k = options.regions.k;
  list_options.threads = options.regions.threads;
  if (order) list_options.tie_rank = *order;
  auto lists = FindNeighborLists(pts, tree, list_options, progress, estimate_normal);
  invalid_count = invalid.load();
  return lists;
}

// Cloud index of work index j: order[j], or j when the work is the cloud.
uint32_t CloudIndex(const std::vector<uint32_t>* order, size_t j) {
  return order ? (*order)[j] : static_cast<uint32_t>(j);
}

// Labels and regions of the work order, in the cloud's order. Regions are
// gathered from the labels in ascending cloud index, so they come sorted.
void ToCloudOrder(const std::vector<uint32_t>& order, int threads, RegionGrowingResult& r) {
  std::vector<int32_t> labels(r.labels.size());
  ParallelFor(order.size(), 1 << 16, threads, [&](size_t begin, size_t end, int) {
    for (size_t j = begin; j < end; ++j) labels[order[j]] = r.labels[j];
  });
  r.labels = std::move(labels);
  for (auto& region : r.regions) region.clear();
  for (size_t i = 0; i < r.labels.size(); ++i) {
    if (r.labels[i] >= 0) r.regions[static_cast<size_t>(r.labels[i])].push_back(static_cast<uint32_t>(i));
  }
}

Status CheckInput(const PointCloud& cloud, const SurfacePreparationOptions& options) {
  if (Status s = ValidateRegionGrowingOptions(options.regions); !s.ok()) return s;
  if (cloud.empty()) return MakeError(ErrorCode::kInvalidData, "surface preparation: the cloud is empty");
  if (Status s = RequireFinitePositions(cloud, "surface preparation"); !s.ok()) return s;
  if (cloud.size() > std::numeric_limits<uint32_t>::max()) {
    return MakeError(ErrorCode::kInvalidArgument, "surface preparation: more than 2^32 points");
  }
  return Status::Ok();
}

// The preparation on `work` (the cloud itself when order is null, else its
// points in that order) with `tree` built on work's positions; results go to
// the cloud in its own order.
Result<SurfacePreparation> Prepare(PointCloud& cloud, const PointCloud& work, const KdTree& tree,
                                   const std::vector<uint32_t>* order, const SurfacePreparationOptions& options,
                                   const Progress& progress) {
  const RegionGrowingOptions& rg = options.regions;
  SurfacePreparation out;
  auto scale = EstimateCloudScale(work, tree, {.max_samples = 20000, .threads = rg.threads}, progress.Sub(0.0, 0.05));
  if (!scale.ok()) {
    return MakeError(scale.error().code, "surface preparation: measuring spacing and noise: " + scale.error().message);
  }
  out.scale = *scale;

  std::vector<Eigen::Vector3f> normals;
  std::vector<float> curvature;
  auto lists = NormalsAndNeighbors(work, tree, order, options, normals, curvature, out.invalid_normals, progress.Sub(0.05, 0.85));
  if (!lists.ok()) return lists.error();
  const size_t n = cloud.size();
  cloud.normals().resize(n);
  cloud.curvature().resize(n);
  std::vector<uint8_t> usable(n);  // in the cloud's order
  std::vector<uint32_t> work_index(order ? n : 0);
  ParallelFor(n, 1 << 16, rg.threads, [&](size_t begin, size_t end, int) {
    for (size_t j = begin; j < end; ++j) {  // distinct targets: no races
      const uint32_t i = CloudIndex(order, j);
      cloud.normals()[i] = normals[j];
      cloud.curvature()[i] = curvature[j];
      usable[i] = normals[j].allFinite();
      if (order) work_index[i] = static_cast<uint32_t>(j);
    }
  });

  // Seeds in the order the cloud's own indices give (curvature, then index),
  // so the regions do not depend on the working order.
  std::vector<uint32_t> seeds = SeedOrder(cloud.curvature(), usable);
  if (order) {
    for (auto& seed : seeds) seed = work_index[seed];
  }

  RegionGrowingOptions resolved = rg;
  if (resolved.curvature_threshold == 0.0) resolved.curvature_threshold = CurvatureThresholdFromNoise(out.scale, rg.k);
  auto regions = GrowRegionsFromSeeds(normals, curvature, *lists, seeds, resolved, progress.Sub(0.85, 1.0));
  if (!regions.ok()) return regions.error();
  out.regions = std::move(*regions);
  if (order) ToCloudOrder(*order, rg.threads, out.regions);
  return out;
}

}  // namespace

Result<SurfacePreparation> PrepareSurfaces(PointCloud& cloud, const SurfacePreparationOptions& options,
                                           const Progress& progress) {
  if (Status s = CheckInput(cloud, options); !s.ok()) return s.error();
  const int threads = options.regions.threads;
  const std::vector<uint32_t> order = ComputeZOrder(cloud.positions(), threads).order;  // work -> cloud index
  PointCloud work(cloud.origin());
  work.positions().resize(cloud.size());
  ParallelFor(order.size(), 1 << 16, threads, [&](size_t begin, size_t end, int) {
    for (size_t j = begin; j < end; ++j) work.positions()[j] = cloud.positions()[order[j]];
  });
  // Leaves of 64: the block radius searches (neighbor_lists.h) return a few
  // hundred points, which larger leaves serve faster (measured 4 % overall).
  const KdTree tree(work.positions(), 64);
  return Prepare(cloud, work, tree, &order, options, progress);
}

Result<SurfacePreparation> PrepareSurfaces(PointCloud& cloud, const KdTree& tree, const SurfacePreparationOptions& options,
                                           const Progress& progress) {
  if (Status s = CheckInput(cloud, options); !s.ok()) return s.error();
  if (tree.size() != cloud.size()) {
    return MakeError(ErrorCode::kInvalidArgument, "surface preparation: the k-d tree was built on another cloud");
  }
  return Prepare(cloud, cloud, tree, nullptr, options, progress);
}

}  // namespace asbuilt
