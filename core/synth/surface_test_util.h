// Checks shared by the primitive tests (test-only, header-only).
//
// SphereTrace finds the first surface point along a ray using nothing but
// Distance(): stepping by the exact unsigned distance can never jump over
// the surface. Agreement with Intersect() checks both at once.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "core/synth/surface.h"

namespace asbuilt::synth::testing {

// nullopt: left the bounds (miss). Sets `converged` false when it ran out of
// steps (a grazing ray), so the caller can skip that ray.
inline std::optional<double> SphereTrace(const Surface& s, const Ray& ray, bool& converged) {
  const Eigen::AlignedBox3d box = s.Bounds();
  const double far = (box.center() - ray.origin).norm() + box.diagonal().norm();
  double t = ray.t_min;
  converged = true;
  for (int i = 0; i < 200000; ++i) {
    const double d = s.Distance(ray.At(t));
    if (d < 1e-10) return t;
    t += d;
    if (t > far) return std::nullopt;
  }
  converged = false;
  return std::nullopt;
}

// Random rays from a sphere around the bounds towards random points in the
// (slightly grown) bounds; Intersect must agree with sphere tracing.
inline void ExpectIntersectMatchesSphereTrace(const Surface& s, uint64_t seed, int rays) {
  Rng rng(seed);
  const Eigen::AlignedBox3d box = s.Bounds();
  const Eigen::Vector3d c = box.center();
  const double radius = box.diagonal().norm();
  int hits = 0, misses = 0, skipped = 0;
  for (int i = 0; i < rays; ++i) {
    Eigen::Vector3d dir(rng.Normal(), rng.Normal(), rng.Normal());
    const Eigen::Vector3d from = c + 1.5 * radius * dir.normalized();
    Eigen::Vector3d target;
    for (int k = 0; k < 3; ++k) {
      const double grow = 0.1 * box.diagonal()[k] + 1e-3;
      target[k] = rng.Uniform(box.min()[k] - grow, box.max()[k] + grow);
    }
    Ray ray{from, (target - from).normalized()};
    bool converged = true;
    const auto traced = SphereTrace(s, ray, converged);
    if (!converged) { ++skipped; continue; }
    const auto hit = s.Intersect(ray);
    ASSERT_EQ(hit.has_value(), traced.has_value()) << "ray " << i << " traced t=" << traced.value_or(-1)
                                                    << " hit t=" << (hit ? hit->t : -1.0);
    if (!hit) { ++misses; continue; }
    ++hits;
    EXPECT_NEAR(hit->t, *traced, 1e-6) << "ray " << i;
    EXPECT_LT(s.Distance(ray.At(hit->t)), 1e-9) << "ray " << i;
    EXPECT_NEAR(hit->normal.norm(), 1.0, 1e-12);
  }
  // Both outcomes must be well represented, or the test proves little.
  EXPECT_GT(hits, rays / 10);
  EXPECT_GT(misses, rays / 20);
  EXPECT_LT(skipped, rays / 100 + 1);
}

inline void ExpectSamplesOnSurface(const Surface& s, const std::vector<SurfaceSample>& samples) {
  for (size_t i = 0; i < samples.size(); ++i) {
    ASSERT_LT(s.Distance(samples[i].position), 1e-6) << "sample " << i;
    ASSERT_NEAR(samples[i].normal.norm(), 1.0, 1e-9) << "sample " << i;
  }
}

// Pearson statistic; for a uniform sampler it stays near the degrees of
// freedom (bins - 1) with spread sqrt(2 dof).
inline double ChiSquare(const std::vector<double>& observed, const std::vector<double>& expected) {
  double chi2 = 0.0;
  for (size_t i = 0; i < observed.size(); ++i) {
    chi2 += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
  }
  return chi2;
}

inline void ExpectChiSquareUniform(const std::vector<double>& observed, const std::vector<double>& expected) {
  const double dof = static_cast<double>(observed.size() - 1);
  EXPECT_LT(ChiSquare(observed, expected), dof + 6.0 * std::sqrt(2.0 * dof));
}

}  // namespace asbuilt::synth::testing
