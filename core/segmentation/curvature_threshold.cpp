#include "core/segmentation/curvature_threshold.h"

#include <algorithm>
#include <numbers>

namespace asbuilt {

double NoisePlaneCurvature(const CloudScale& scale, int k) {
  const double noise2 = scale.noise * scale.noise;
  const double in_plane = static_cast<double>(k) * scale.spacing * scale.spacing / (2.0 * std::numbers::pi);
  const double total = noise2 + in_plane;
  return total > 0.0 ? noise2 / total : 0.0;
}

double CurvatureThresholdFromNoise(const CloudScale& scale, int k) {
  return std::clamp(kNoiseCurvatureFactor * NoisePlaneCurvature(scale, k), kMinCurvatureThreshold,
                    kMaxCurvatureThreshold);
}

}  // namespace asbuilt
