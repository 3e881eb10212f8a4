// Small analytic clouds for the geometry tests (planes, spheres, random
// boxes) with a deterministic generator, so expectations are exact.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>

#include "core/cloud/point_cloud.h"

namespace asbuilt::testing {

// Portable normal deviates (std::normal_distribution is implementation-defined).
class TestRng {
 public:
  explicit TestRng(uint64_t seed) : gen_(seed) {}
  double Uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }
  double Uniform(double a, double b) { return a + (b - a) * Uniform(); }
  double Normal() {
    const double u1 = std::max(Uniform(), 1e-300);
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::mt19937_64 gen_;
};

// Grid on the plane z = 0 with the given spacing, noise sigma along z.
inline PointCloud PlaneGrid(int nx, int ny, double spacing, double sigma, uint64_t seed,
                            const Eigen::Vector3d& origin = Eigen::Vector3d::Zero()) {
  TestRng rng(seed);
  PointCloud cloud(origin);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      cloud.AddGlobal(origin + Eigen::Vector3d(i * spacing, j * spacing, sigma * rng.Normal()));
    }
  }
  return cloud;
}

inline PointCloud RandomBox(size_t n, double size, uint64_t seed) {
  TestRng rng(seed);
  PointCloud cloud;
  for (size_t i = 0; i < n; ++i) {
    cloud.AddGlobal({rng.Uniform(0, size), rng.Uniform(0, size), rng.Uniform(0, size)});
  }
  return cloud;
}

inline PointCloud SpherePoints(size_t n, double radius, uint64_t seed) {
  TestRng rng(seed);
  PointCloud cloud;
  for (size_t i = 0; i < n; ++i) {
    Eigen::Vector3d d(rng.Normal(), rng.Normal(), rng.Normal());
    cloud.AddGlobal(radius * d.normalized());
  }
  return cloud;
}

}  // namespace asbuilt::testing
