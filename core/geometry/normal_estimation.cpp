#include "core/geometry/normal_estimation.h"

#include <atomic>
#include <cmath>
#include <numbers>
#include <limits>
#include <vector>

#include "core/common/parallel_for.h"
#include "core/geometry/finite_check.h"
#include "core/geometry/local_pca.h"
#include "core/geometry/local_quadric.h"

namespace asbuilt {

namespace {

Eigen::Vector3f OrientUp(const Eigen::Vector3f& n) {
  constexpr float kEps = 1e-4f;
  for (int axis : {2, 0, 1}) {
    if (std::abs(n[axis]) > kEps) return n[axis] < 0 ? Eigen::Vector3f(-n) : n;
  }
  return n;
}

}  // namespace

Result<NormalReport> EstimateNormals(PointCloud& cloud, const KdTree& tree,
                                     const NormalOptions& options, const Progress& progress) {
  using Mode = NeighborhoodOptions::Mode;
  const NeighborhoodOptions& nb = options.neighborhood;
  if (Status s = ValidateNeighborhood(nb); !s.ok()) return s.error();
  if (cloud.empty()) return MakeError(ErrorCode::kInvalidData, "cannot estimate normals of an empty cloud");
  if (Status s = RequireFinitePositions(cloud, "normal estimation"); !s.ok()) return s.error();
  if (tree.size() != cloud.size()) {
    return MakeError(ErrorCode::kInvalidArgument, "k-d tree was built on another cloud");
  }

  NormalReport report;
  float radius = std::numeric_limits<float>::infinity();
  int cap = nb.k;
  if (nb.mode == Mode::kRadius) {
    radius = static_cast<float>(nb.radius);
    cap = nb.max_neighbors;
  } else if (nb.mode == Mode::kAuto) {
    auto scale = EstimateCloudScale(cloud, tree, {.max_samples = 20000, .threads = options.threads},
                                    progress.Sub(0.0, 0.1));
    if (!scale.ok()) return scale.error();
    report.scale = *scale;
    radius = static_cast<float>(AutoRadius(*scale, nb.target_normal_error_deg));
    cap = nb.max_neighbors;
  }
  report.radius = std::isinf(radius) ? 0.0 : radius;
  report.k = cap;

  const auto& pts = cloud.positions();
  const size_t n = pts.size();
  cloud.normals().resize(n);
  cloud.curvature().resize(n);
  std::optional<Eigen::Vector3f> viewpoint;
  if (options.viewpoint) viewpoint = cloud.LocalFromGlobal(*options.viewpoint);

  std::atomic<size_t> invalid{0};
  std::atomic<size_t> fallback{0};
  const int fallback_k = nb.mode == Mode::kAuto ? nb.sparse_fallback_k : 0;
  std::atomic<uint64_t> neighbor_total{0};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const bool adaptive = nb.mode == Mode::kAuto && nb.adapt_to_local_density;
  const bool quadric = options.model == NormalModel::kQuadric;
  const bool ok = ParallelFor(n, 2048, options.threads, [&](size_t begin, size_t end, int) {
    std::vector<uint32_t> idx;
    std::vector<float> d2;
    idx.reserve(cap);
    d2.reserve(cap);
    size_t local_invalid = 0;
    size_t local_fallback = 0;
    uint64_t local_neighbors = 0;
    for (size_t i = begin; i < end; ++i) {
      tree.RadiusCapped(pts[i], radius, cap, idx, d2);
      if (adaptive && !idx.empty() && static_cast<int>(idx.size()) < cap) {
        // Local spacing from the count in the cloud-wide radius (as
        // EstimateCloudScale does from a density): sparse parts (far from the
        // station, grazing walls) get the radius their density needs, never
        // less than the cloud-wide one. Dense parts need no second query.
        const double local_spacing = radius * std::sqrt(std::numbers::pi / static_cast<double>(idx.size()));
        const auto r_i = static_cast<float>(
            AutoRadius({local_spacing, report.scale.noise, 0}, nb.target_normal_error_deg));
        if (r_i > 1.25f * radius) tree.RadiusCapped(pts[i], r_i, cap, idx, d2);
      }
      if (fallback_k > 0 && static_cast<int>(idx.size()) < fallback_k) {
        tree.Knn(pts[i], fallback_k, idx, d2);
        ++local_fallback;
      }
      local_neighbors += idx.size();
      LocalPca pca;
      if (static_cast<int>(idx.size()) >= nb.min_neighbors) pca = ComputeLocalPca(pts, idx, pts[i]);
      if (!pca.valid) {
        cloud.normals()[i] = Eigen::Vector3f::Constant(nan);
        cloud.curvature()[i] = nan;
        ++local_invalid;
        continue;
      }
      Eigen::Vector3f normal = pca.normal;
      if (quadric) {
        // The quadric's tangent plane at the point itself: unbiased where the
        // neighbourhood is one-sided on a curved surface (a pipe seen from
        // one side), where the PCA plane tilts.
        const LocalQuadric q = FitLocalQuadric(pts, idx, pts[i], pca);
        if (q.valid) {
          const Eigen::Vector3d nl(-q.coefficients[3], -q.coefficients[4], 1.0);
          normal = (q.frame * nl.normalized()).cast<float>();
        }
      }
      if (viewpoint) {
        if (normal.dot(*viewpoint - pts[i]) < 0.0f) normal = -normal;
      } else {
        normal = OrientUp(normal);
      }
      cloud.normals()[i] = normal;
      cloud.curvature()[i] = pca.curvature;
    }
    invalid += local_invalid;
    fallback += local_fallback;
    neighbor_total += local_neighbors;
  }, progress.Sub(nb.mode == Mode::kAuto ? 0.1 : 0.0, 1.0), "normals");
  if (!ok) return MakeError(ErrorCode::kCancelled, "normal estimation cancelled");
  report.invalid = invalid.load();
  report.sparse_fallback = fallback.load();
  report.mean_neighbors = static_cast<double>(neighbor_total.load()) / static_cast<double>(n);
  return report;
}

Result<NormalReport> EstimateNormals(PointCloud& cloud, const NormalOptions& options,
                                     const Progress& progress) {
  const KdTree tree(cloud.positions());
  return EstimateNormals(cloud, tree, options, progress);
}

}  // namespace asbuilt
