#include "core/geometry/statistical_outlier_removal.h"

#include <cmath>

#include "core/common/parallel_for.h"
#include "core/geometry/finite_check.h"

namespace asbuilt {

Result<OutlierResult> FindStatisticalOutliers(const PointCloud& cloud, const KdTree& tree,
                                              const OutlierOptions& options,
                                              const Progress& progress) {
  if (options.k < 1 || options.k > 10000) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "outlier k must be in [1, 10000], got " + std::to_string(options.k));
  }
  if (!(options.std_ratio >= 0.0) || !std::isfinite(options.std_ratio)) {
    return MakeError(ErrorCode::kInvalidArgument, "outlier std_ratio must be >= 0");
  }
  if (cloud.size() <= static_cast<size_t>(options.k)) {
    return MakeError(ErrorCode::kDegenerate, "outlier removal with k = " + std::to_string(options.k) +
                                                 " needs more than k points, got " +
                                                 std::to_string(cloud.size()));
  }
  if (tree.size() != cloud.size()) {
    return MakeError(ErrorCode::kInvalidArgument, "k-d tree was built on another cloud");
  }
  if (Status s = RequireFinitePositions(cloud, "outlier removal"); !s.ok()) return s.error();
  const auto& pts = cloud.positions();
  std::vector<double> mean_dist(pts.size());
  const bool ok = ParallelFor(pts.size(), 4096, options.threads, [&](size_t b, size_t e, int) {
    std::vector<uint32_t> idx;
    std::vector<float> d2;
    for (size_t i = b; i < e; ++i) {
      tree.Knn(pts[i], options.k + 1, idx, d2);
      // Skip the query itself (the first hit at distance 0 with its own index).
      double sum = 0.0;
      int used = 0;
      for (size_t j = 0; j < idx.size() && used < options.k; ++j) {
        if (idx[j] == i) continue;
        sum += std::sqrt(static_cast<double>(d2[j]));
        ++used;
      }
      mean_dist[i] = used ? sum / used : 0.0;
    }
  }, progress.Sub(0.0, 0.9), "outlier_removal");
  if (!ok) return MakeError(ErrorCode::kCancelled, "outlier removal cancelled");

  OutlierResult result;
  double sum = 0.0, sum_sq = 0.0;
  for (const double d : mean_dist) {
    sum += d;
    sum_sq += d * d;
  }
  const double n = static_cast<double>(mean_dist.size());
  result.mean_distance = sum / n;
  result.stddev_distance = std::sqrt(std::max(0.0, (sum_sq - sum * sum / n) / (n - 1.0)));
  result.threshold = result.mean_distance + options.std_ratio * result.stddev_distance;
  result.inliers.reserve(mean_dist.size());
  for (size_t i = 0; i < mean_dist.size(); ++i) {
    if (mean_dist[i] <= result.threshold) result.inliers.push_back(static_cast<uint32_t>(i));
  }
  result.outliers = mean_dist.size() - result.inliers.size();
  progress.Update("outlier_removal", 1.0);
  return result;
}

Result<PointCloud> RemoveStatisticalOutliers(const PointCloud& cloud, const OutlierOptions& options,
                                             const Progress& progress) {
  const KdTree tree(cloud.positions());
  auto found = FindStatisticalOutliers(cloud, tree, options, progress);
  if (!found.ok()) return found.error();
  return cloud.Gather(found->inliers);
}

}  // namespace asbuilt
