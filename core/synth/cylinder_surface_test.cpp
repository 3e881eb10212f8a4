#include "core/synth/cylinder_surface.h"

#include <gtest/gtest.h>

#include <numbers>

#include "core/synth/surface_test_util.h"

namespace asbuilt::synth {
namespace {

using Eigen::Vector3d;

CylinderSurface Make(CylinderCaps caps = {}) {
  return CylinderSurface::Create(Vector3d::Zero(), Vector3d::UnitZ(), 1.0, 2.0, caps).value();
}

TEST(CylinderSurface, RayHitsMatchAnalyticAnswers) {
  const CylinderSurface open = Make();
  auto hit = open.Intersect({Vector3d(-5, 0, 0.5), Vector3d::UnitX()});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 4.0, 1e-12);
  EXPECT_NEAR((hit->normal - Vector3d(-1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(hit->part, 0);
  // From inside, the far wall.
  hit = open.Intersect({Vector3d(0, 0, 1), Vector3d::UnitX()});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 1.0, 1e-12);
  // Oblique: enters at x = -1 + ..., solved by hand: from (-3, 0.6, 1) along x hits x = -0.8.
  hit = open.Intersect({Vector3d(-3, 0.6, 1), Vector3d::UnitX()});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 2.2, 1e-12);
  EXPECT_FALSE(open.Intersect({Vector3d(-5, 0, 2.5), Vector3d::UnitX()}));  // above
  EXPECT_FALSE(open.Intersect({Vector3d(0, 0, -5), Vector3d::UnitZ()}));    // through the open end
  Ray short_ray{Vector3d(-5, 0, 0.5), Vector3d::UnitX()};
  short_ray.t_max = 3.9;
  EXPECT_FALSE(open.Intersect(short_ray));
}

TEST(CylinderSurface, CapsAndRingsAreHit) {
  CylinderCaps caps;
  caps.start = caps.end = true;
  const CylinderSurface closed = Make(caps);
  auto hit = closed.Intersect({Vector3d(0.2, 0, -5), Vector3d::UnitZ()});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 5.0, 1e-12);
  EXPECT_EQ(hit->part, 1);
  EXPECT_NEAR((hit->normal - Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);
  hit = closed.Intersect({Vector3d(0.2, 0, 7), -Vector3d::UnitZ()});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 5.0, 1e-12);
  EXPECT_EQ(hit->part, 2);

  caps.start_inner_radius = 0.5;  // a flange face around a pipe
  const CylinderSurface ring = Make(caps);
  // Through the hole of the start ring, onto the inside of the end disk.
  hit = ring.Intersect({Vector3d(0.2, 0, -5), Vector3d::UnitZ()});
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->part, 2);
  EXPECT_NEAR(hit->t, 7.0, 1e-12);
  hit = ring.Intersect({Vector3d(0.7, 0, -5), Vector3d::UnitZ()});
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->part, 1);
}

TEST(CylinderSurface, DistanceIsExactOnConstructedPoints) {
  const CylinderSurface open = Make();
  EXPECT_NEAR(open.Distance({1.3, 0, 1}), 0.3, 1e-12);
  EXPECT_NEAR(open.Distance({0, 0.9, 1}), 0.1, 1e-12);
  EXPECT_NEAR(open.Distance({1.3, 0, 2.4}), 0.5, 1e-12);  // beyond the rim: 0.3-0.4-0.5
  EXPECT_NEAR(open.Distance({0, 0, 2.4}), std::hypot(1.0, 0.4), 1e-12);
  CylinderCaps caps;
  caps.end = true;
  EXPECT_NEAR(Make(caps).Distance({0, 0, 2.4}), 0.4, 1e-12);
  EXPECT_NEAR(Make(caps).Distance({0.5, 0, 2.4}), 0.4, 1e-12);
  caps.end_inner_radius = 0.6;
  EXPECT_NEAR(Make(caps).Distance({0.3, 0, 2.4}), 0.5, 1e-12);
}

TEST(CylinderSurface, IntersectAgreesWithSphereTracing) {
  CylinderCaps caps;
  caps.start = caps.end = true;
  caps.end_inner_radius = 0.2;
  const auto tilted = CylinderSurface::Create({1, 2, 3}, Vector3d(1, -0.5, 0.3), 0.4, 2.5, caps).value();
  testing::ExpectIntersectMatchesSphereTrace(tilted, 11, 3000);
  const auto open = CylinderSurface::Create({0, 0, 0}, Vector3d(0.2, 1, 0.1), 0.15, 3.0).value();
  testing::ExpectIntersectMatchesSphereTrace(open, 12, 3000);
}

TEST(CylinderSurface, SamplesAreOnTheSurfaceAndUniformByArea) {
  CylinderCaps caps;
  caps.start = true;
  const auto s = CylinderSurface::Create({0, 0, 0}, Vector3d::UnitZ(), 0.5, 3.0, caps).value();
  Rng rng(3);
  std::vector<SurfaceSample> samples;
  s.SampleSurface(rng, 20000.0, samples);
  EXPECT_NEAR(static_cast<double>(samples.size()), s.Area() * 20000.0, 2.0);
  testing::ExpectSamplesOnSurface(s, samples);
  // 6 height x 8 angle bins on the side plus the cap, expected by area.
  std::vector<double> observed(49, 0.0), expected(49, 0.0);
  const double n = static_cast<double>(samples.size());
  const double lateral = 2 * std::numbers::pi * 0.5 * 3.0;
  for (int i = 0; i < 48; ++i) expected[i] = n * lateral / 48 / s.Area();
  expected[48] = n * std::numbers::pi * 0.25 / s.Area();
  for (const auto& p : samples) {
    if (p.part == 1) { ++observed[48]; continue; }
    const int h = std::min(5, static_cast<int>(p.position.z() / 0.5));
    double a = std::atan2(p.position.y(), p.position.x()) + std::numbers::pi;
    const int k = std::min(7, static_cast<int>(a / (2 * std::numbers::pi) * 8));
    ++observed[h * 8 + k];
  }
  testing::ExpectChiSquareUniform(observed, expected);
}

TEST(CylinderSurface, RejectsDegenerateParameters) {
  EXPECT_EQ(CylinderSurface::Create({0, 0, 0}, Vector3d::UnitZ(), 0.0, 1.0).error().code,
            ErrorCode::kInvalidArgument);
  EXPECT_NE(CylinderSurface::Create({0, 0, 0}, Vector3d::UnitZ(), 1.0, -1.0).error().message.find("length"),
            std::string::npos);
  EXPECT_FALSE(CylinderSurface::Create({0, 0, 0}, Vector3d::Zero(), 1.0, 1.0).ok());
  EXPECT_FALSE(CylinderSurface::Create({std::nan(""), 0, 0}, Vector3d::UnitZ(), 1.0, 1.0).ok());
  CylinderCaps caps;
  caps.start_inner_radius = 1.5;
  EXPECT_FALSE(CylinderSurface::Create({0, 0, 0}, Vector3d::UnitZ(), 1.0, 1.0, caps).ok());
}

}  // namespace
}  // namespace asbuilt::synth
