#include "core/geometry/duplicate_removal.h"

#include <cmath>

#include "core/common/parallel_for.h"
#include "core/geometry/finite_check.h"
#include "core/geometry/cloud_statistics.h"
#include "core/geometry/kdtree.h"

namespace asbuilt {

namespace {

Result<double> DefaultTolerance(const PointCloud& cloud, const KdTree& tree) {
  if (cloud.size() < 20) return 1e-3;
  auto scale = EstimateCloudScale(cloud, tree, {.max_samples = 5000, .threads = 0});
  if (!scale.ok()) {
    if (scale.error().code == ErrorCode::kDegenerate) return 1e-3;  // e.g. all points coincide
    return scale.error();
  }
  return std::min(1e-3, 0.1 * scale->spacing);
}

}  // namespace

Result<DuplicateResult> FindNearDuplicates(const PointCloud& cloud, const DuplicateOptions& options,
                                           const Progress& progress) {
  if (!(options.tolerance >= 0.0) || !std::isfinite(options.tolerance)) {
    return MakeError(ErrorCode::kInvalidArgument, "duplicate tolerance must be >= 0 m");
  }
  if (Status s = RequireFinitePositions(cloud, "duplicate removal"); !s.ok()) return s.error();
  const auto& pts = cloud.positions();
  const KdTree tree(pts);
  DuplicateResult result;
  if (options.tolerance > 0.0) {
    result.tolerance = options.tolerance;
  } else {
    auto tol = DefaultTolerance(cloud, tree);
    if (!tol.ok()) return tol.error();
    result.tolerance = *tol;
  }
  const auto tol = static_cast<float>(result.tolerance);
  // Only points with another point within the tolerance can be removed, and
  // such a neighbour is itself such a point. So a parallel pass finds these
  // candidates, and the order-dependent greedy rule (keep a point unless a
  // kept earlier point is within the tolerance) runs over them alone.
  std::vector<uint8_t> candidate(pts.size(), 0);
  const bool ok = ParallelFor(pts.size(), 8192, 0, [&](size_t b, size_t e, int) {
    std::vector<uint32_t> idx;
    std::vector<float> d2;
    for (size_t i = b; i < e; ++i) {
      tree.RadiusCapped(pts[i], tol, 2, idx, d2);
      candidate[i] = idx.size() > 1;
    }
  }, progress.Sub(0.0, 0.8), "duplicates");
  if (!ok) return MakeError(ErrorCode::kCancelled, "duplicate removal cancelled");
  std::vector<uint8_t> removed(pts.size(), 0);
  std::vector<uint32_t> idx;
  std::vector<float> d2;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (!candidate[i]) continue;
    tree.Radius(pts[i], tol, idx, d2);
    for (const uint32_t j : idx) {
      if (j < i && !removed[j]) {
        removed[i] = 1;
        break;
      }
    }
  }
  result.kept.reserve(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    if (!removed[i]) result.kept.push_back(static_cast<uint32_t>(i));
  }
  result.removed = pts.size() - result.kept.size();
  progress.Update("duplicates", 1.0);
  return result;
}

Result<PointCloud> RemoveNearDuplicates(const PointCloud& cloud, const DuplicateOptions& options,
                                        const Progress& progress) {
  auto found = FindNearDuplicates(cloud, options, progress);
  if (!found.ok()) return found.error();
  return cloud.Gather(found->kept);
}

}  // namespace asbuilt
