// Test-only helpers of the inspector tests (header-only, not in the
// library): clouds with a known spacing and files written byte by byte.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "core/cloud/point_cloud.h"

namespace asbuilt::inspect::testing {

// An n x n grid of pitch `pitch` in a plane tilted 20 degrees about x,
// starting at `corner` (global metres), each point moved by up to
// `jitter` x pitch in the plane (fixed seed). The areal density is
// 1 / pitch^2 / cos(0) regardless of the jitter, so the expected spacing is
// the pitch.
inline PointCloud MakeGridCloud(int n, double pitch, const Eigen::Vector3d& corner,
                                double jitter = 0.1) {
  PointCloud cloud;
  cloud.SetOrigin(Eigen::Vector3d(std::round(corner.x()), std::round(corner.y()), std::round(corner.z())));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  const double c = std::cos(20.0 * 3.14159265358979 / 180.0);
  const double s = std::sin(20.0 * 3.14159265358979 / 180.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double a = (i + u(rng)) * pitch;
      const double b = (j + u(rng)) * pitch;
      cloud.AddGlobal(corner + Eigen::Vector3d(a, b * c, b * s));
    }
  }
  return cloud;
}

}  // namespace asbuilt::inspect::testing
