#include "core/geometry/cloud_statistics.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/common/parallel_for.h"
#include "core/geometry/finite_check.h"
#include "core/geometry/local_pca.h"
#include "core/geometry/local_quadric.h"

namespace asbuilt {

namespace {

double Median(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

std::vector<uint32_t> StridedSample(size_t n, size_t max_samples) {
  const size_t count = std::min(n, max_samples);
  std::vector<uint32_t> out(count);
  for (size_t i = 0; i < count; ++i) out[i] = static_cast<uint32_t>(i * n / count);
  return out;
}

}  // namespace

Result<CloudScale> EstimateCloudScale(const PointCloud& cloud, const KdTree& tree,
                                      const CloudScaleOptions& options,
                                      const Progress& progress) {
  if (cloud.size() < 20) {
    return MakeError(ErrorCode::kDegenerate, "cloud scale needs at least 20 points, got " +
                                                 std::to_string(cloud.size()));
  }
  if (tree.size() != cloud.size()) {
    return MakeError(ErrorCode::kInvalidArgument, "k-d tree was built on another cloud");
  }
  if (Status s = RequireFinitePositions(cloud, "cloud scale"); !s.ok()) return s.error();
  const auto& pts = cloud.positions();
  const std::vector<uint32_t> sample = StridedSample(pts.size(), std::max<size_t>(options.max_samples, 10));

  // Spacing from the areal density around each sample: the 16 nearest
  // points cover pi r16^2, so spacing = 1/sqrt(density) = r16 sqrt(pi/16).
  // Unlike the nearest-neighbour distance this is unbiased for random
  // (photogrammetric) samples as well as for scanner grids.
  constexpr int kDensityK = 16;
  std::vector<double> local_spacing(sample.size(), -1.0);
  const bool ok = ParallelFor(sample.size(), 512, options.threads, [&](size_t b, size_t e, int) {
    std::vector<uint32_t> idx;
    std::vector<float> d2;
    for (size_t s = b; s < e; ++s) {
      tree.Knn(pts[sample[s]], kDensityK + 1, idx, d2);
      if (idx.size() < static_cast<size_t>(kDensityK + 1) || !(d2.back() > 0.0f)) continue;
      local_spacing[s] = std::sqrt(static_cast<double>(d2.back()) * std::numbers::pi / kDensityK);
    }
  }, progress.Sub(0.0, 0.5), "scale");
  if (!ok) return MakeError(ErrorCode::kCancelled, "cancelled");
  std::vector<double> spacings;
  for (const double d : local_spacing) {
    if (d > 0.0) spacings.push_back(d);
  }
  if (spacings.empty()) return MakeError(ErrorCode::kDegenerate, "all points coincide");
  CloudScale scale;
  scale.spacing = Median(spacings);
  scale.samples = spacings.size();

  // Noise: RMS residual of a local quadric at ~50 neighbours. A quadric
  // (not a plane) so that pipes and other curved parts read as their noise,
  // not their curvature.
  const float radius = static_cast<float>(4.0 * scale.spacing);
  std::vector<double> rms(sample.size(), -1.0);
  const bool ok2 = ParallelFor(sample.size(), 256, options.threads, [&](size_t b, size_t e, int) {
    std::vector<uint32_t> idx;
    std::vector<float> d2;
    for (size_t s = b; s < e; ++s) {
      tree.RadiusCapped(pts[sample[s]], radius, 256, idx, d2);
      if (idx.size() < 16) continue;
      const LocalPca pca = ComputeLocalPca(pts, idx, pts[sample[s]]);
      const LocalQuadric quadric = FitLocalQuadric(pts, idx, pts[sample[s]], pca);
      if (quadric.valid) rms[s] = quadric.rms;
    }
  }, progress.Sub(0.5, 1.0), "scale");
  if (!ok2) return MakeError(ErrorCode::kCancelled, "cancelled");
  std::vector<double> residuals;
  for (const double r : rms) {
    if (r >= 0.0) residuals.push_back(r);
  }
  scale.noise = Median(residuals);
  return scale;
}

}  // namespace asbuilt
