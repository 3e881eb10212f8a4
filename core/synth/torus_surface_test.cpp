#include "core/synth/torus_surface.h"

#include <gtest/gtest.h>

#include <numbers>

#include "core/synth/surface_test_util.h"

namespace asbuilt::synth {
namespace {

using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

TorusSurface Quarter() {
  return TorusSurface::Create(Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitZ(), 2.0, 0.5, kPi / 2).value();
}

TEST(TorusSurface, RayHitsMatchAnalyticAnswers) {
  const TorusSurface t = Quarter();
  const double c = std::sqrt(0.5);
  auto hit = t.Intersect({Vector3d(2 * c, 2 * c, 5), -Vector3d::UnitZ()});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 4.5, 1e-10);
  EXPECT_NEAR((hit->normal - Vector3d::UnitZ()).norm(), 0.0, 1e-9);
  const Vector3d d30(std::cos(kPi / 6), std::sin(kPi / 6), 0);
  hit = t.Intersect({Vector3d::Zero(), d30});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 1.5, 1e-10);
  EXPECT_NEAR((hit->normal + d30).norm(), 0.0, 1e-9);
  // Outside the sweep: no surface.
  EXPECT_FALSE(t.Intersect({Vector3d::Zero(), Vector3d(std::cos(3.5), std::sin(3.5), 0)}));
  // Along y = sqrt(3): the part at x < 0 is outside the sweep; the ray enters
  // the open end at x = 0 and leaves through the outer wall at x = sqrt(3.25).
  hit = t.Intersect({Vector3d(-5, std::sqrt(3.0), 0), Vector3d::UnitX()});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 5.0 + std::sqrt(3.25), 1e-9);
  EXPECT_NEAR((hit->normal - Vector3d(std::sqrt(3.25), std::sqrt(3.0), 0) / 2.5).norm(), 0.0, 1e-9);
  // A far-away scanner (1 km) still gets an exact hit.
  hit = t.Intersect({Vector3d(2 * c, 2 * c, 1000), -Vector3d::UnitZ()});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 999.5, 1e-8);
}

TEST(TorusSurface, DistanceIsExactOnConstructedPoints) {
  const TorusSurface t = Quarter();
  const double c = std::sqrt(0.5);
  EXPECT_NEAR(t.Distance({3 * c, 3 * c, 0}), 0.5, 1e-12);
  EXPECT_NEAR(t.Distance({2 * c, 2 * c, 0}), 0.5, 1e-12);  // tube centre
  EXPECT_NEAR(t.Distance({2 * c, 2 * c, 0.8}), 0.3, 1e-12);
  EXPECT_NEAR(t.Distance({0, 0, 0}), 1.5, 1e-12);
  // Out of the sweep: nearest end circle (worked out by hand: 2.5).
  EXPECT_NEAR(t.Distance({-2, 0, 0}), 2.5, 1e-12);
  // Just past the start, beside the rim: 0.3 along -y from the end circle.
  EXPECT_NEAR(t.Distance({2.5, -0.3, 0}), 0.3, 1e-12);
}

TEST(TorusSurface, IntersectAgreesWithSphereTracing) {
  testing::ExpectIntersectMatchesSphereTrace(Quarter(), 31, 3000);
  const auto elbow = TorusSurface::Create({3, 1, -2}, Vector3d(0.3, 1, 0.2), Vector3d(1, -0.2, -0.5), 0.23,
                                          0.084, kPi / 2 * 0.66)
                         .value();
  testing::ExpectIntersectMatchesSphereTrace(elbow, 32, 3000);
  const auto full = TorusSurface::Create({0, 0, 0}, Vector3d::UnitX(), Vector3d(0, 1, 1), 1.0, 0.3, 2 * kPi).value();
  testing::ExpectIntersectMatchesSphereTrace(full, 33, 3000);
}

TEST(TorusSurface, BoundsContainTheSurface) {
  const auto elbow = TorusSurface::Create({3, 1, -2}, Vector3d(0.3, 1, 0.2), Vector3d(1, -0.2, -0.5), 0.5, 0.1, 2.0)
                         .value();
  Rng rng(5);
  std::vector<SurfaceSample> samples;
  elbow.SampleCount(rng, 5000, samples);
  Eigen::AlignedBox3d tight;
  for (const auto& s : samples) {
    EXPECT_TRUE(elbow.Bounds().contains(s.position));
    tight.extend(s.position);
  }
  // Conservative by at most the tube radius per side (arc box grown by r).
  EXPECT_LT((elbow.Bounds().diagonal() - tight.diagonal()).maxCoeff(), 2 * 0.1);
}

TEST(TorusSurface, SamplesAreOnTheSurfaceAndUniformByArea) {
  const TorusSurface t = Quarter();
  Rng rng(6);
  std::vector<SurfaceSample> samples;
  t.SampleSurface(rng, 10000.0, samples);
  EXPECT_NEAR(static_cast<double>(samples.size()), t.Area() * 10000.0, 2.0);
  testing::ExpectSamplesOnSurface(t, samples);
  // Bins: 4 along the sweep x 8 around the tube; the area of a tube bin is
  // proportional to the integral of (R + r cos psi).
  const int na = 4, np = 8;
  std::vector<double> observed(na * np, 0.0), expected(na * np, 0.0);
  double total = 0;
  for (int a = 0; a < na; ++a) {
    for (int p = 0; p < np; ++p) {
      const double p0 = -kPi + 2 * kPi * p / np, p1 = -kPi + 2 * kPi * (p + 1) / np;
      total += expected[a * np + p] = 2.0 * (p1 - p0) + 0.5 * (std::sin(p1) - std::sin(p0));
    }
  }
  for (auto& e : expected) e *= static_cast<double>(samples.size()) / total;
  for (const auto& s : samples) {
    const Vector3d q = s.position;
    const double a = std::atan2(q.y(), q.x());
    const double rho = std::hypot(q.x(), q.y());
    const double psi = std::atan2(q.z(), rho - 2.0);
    const int ia = std::clamp(static_cast<int>(a / (kPi / 2) * na), 0, na - 1);
    const int ip = std::clamp(static_cast<int>((psi + kPi) / (2 * kPi) * np), 0, np - 1);
    ++observed[ia * np + ip];
  }
  testing::ExpectChiSquareUniform(observed, expected);
  EXPECT_NEAR(t.Area(), 2 * kPi * 0.5 * 2.0 * kPi / 2, 1e-12);
}

TEST(TorusSurface, RejectsDegenerateParameters) {
  EXPECT_EQ(TorusSurface::Create({0, 0, 0}, Vector3d::UnitX(), Vector3d::UnitZ(), 0.4, 0.5, 1.0).error().code,
            ErrorCode::kInvalidArgument);
  EXPECT_FALSE(TorusSurface::Create({0, 0, 0}, Vector3d::UnitX(), Vector3d::UnitZ(), 2, 0.5, 0.0).ok());
  EXPECT_FALSE(TorusSurface::Create({0, 0, 0}, Vector3d::UnitZ(), Vector3d::UnitZ(), 2, 0.5, 1.0).ok());
}

}  // namespace
}  // namespace asbuilt::synth
