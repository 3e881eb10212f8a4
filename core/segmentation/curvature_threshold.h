// The default curvature threshold of region growing, derived from the
// measured noise instead of PCL's fixed 0.05 (which is right for one
// density and one scanner only).
//
// A plane with noise sigma seen through its k nearest points at spacing s:
// they cover a disc of radius r with pi r^2 = k s^2, whose in-plane
// variances are r^2 / 4, and the noise gives the smallest eigenvalue
// sigma^2, so the surface variation of a noisy plane is
//     c = sigma^2 / (sigma^2 + k s^2 / (2 pi)).
// The threshold is a multiple of that (kNoiseCurvatureFactor), so noisy
// planes and gently curved surfaces spread their regions while edges,
// corners and clutter (c of 0.05 and above) do not.
#pragma once

#include "core/geometry/cloud_statistics.h"

namespace asbuilt {

// Headroom over the noise-only curvature: scans are denser near the station
// than the median spacing (the curvature of noise grows as 1/s^2).
inline constexpr double kNoiseCurvatureFactor = 8.0;
// Never below this (a noise-free cloud would otherwise let no point spread).
inline constexpr double kMinCurvatureThreshold = 1e-4;
// Never above this: edges between surfaces must not spread.
inline constexpr double kMaxCurvatureThreshold = 0.05;

double NoisePlaneCurvature(const CloudScale& scale, int k);
double CurvatureThresholdFromNoise(const CloudScale& scale, int k);

}  // namespace asbuilt
