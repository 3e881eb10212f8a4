#include "core/bim_scan/spacing_quantile.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace asbuilt::bim_scan {

double SpacingQuantile(std::span<const Eigen::Vector3f> points, const KdTree& tree, double quantile, size_t samples,
                       int k) {
  if (points.size() <= static_cast<size_t>(k) || samples == 0) return 0.0;
  const size_t stride = std::max<size_t>(1, points.size() / samples);
  std::vector<double> spacing;
  std::vector<uint32_t> idx;
  std::vector<float> d2;
  const double scale = std::sqrt(std::numbers::pi / k);
  for (size_t i = 0; i < points.size(); i += stride) {
    tree.Knn(points[i], k + 1, idx, d2);  // the point itself first
    if (d2.size() < static_cast<size_t>(k + 1)) continue;
    spacing.push_back(std::sqrt(static_cast<double>(d2.back())) * scale);
  }
  if (spacing.empty()) return 0.0;
  const size_t at = std::min(spacing.size() - 1,
                             static_cast<size_t>(std::clamp(quantile, 0.0, 1.0) * static_cast<double>(spacing.size())));
  std::nth_element(spacing.begin(), spacing.begin() + static_cast<std::ptrdiff_t>(at), spacing.end());
  return spacing[at];
}

}  // namespace asbuilt::bim_scan
