#include "core/synth/cone_surface.h"

#include <gtest/gtest.h>

#include "core/synth/surface_test_util.h"

namespace asbuilt::synth {
namespace {

using Eigen::Vector3d;

ConeSurface Make(bool caps = false) {
  return ConeSurface::Create(Vector3d::Zero(), Vector3d::UnitZ(), 1.0, 0.5, 0.25, caps, caps).value();
}

TEST(ConeSurface, RayHitsMatchAnalyticAnswers) {
  const ConeSurface cone = Make();
  auto hit = cone.Intersect({Vector3d(-5, 0, 0.5), Vector3d::UnitX()});  // radius 0.375 at z 0.5
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 5.0 - 0.375, 1e-12);
  EXPECT_NEAR((hit->normal - Vector3d(-1, 0, 0.25).normalized()).norm(), 0.0, 1e-12);
  hit = cone.Intersect({Vector3d(0, -5, 0.0 + 1e-12), Vector3d::UnitY()});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 4.5, 1e-9);
  EXPECT_FALSE(cone.Intersect({Vector3d(-5, 0, 1.5), Vector3d::UnitX()}));  // the apex side is cut off
  EXPECT_FALSE(cone.Intersect({Vector3d(0.1, 0, -5), Vector3d::UnitZ()}));  // open ends
  const ConeSurface capped = Make(true);
  hit = capped.Intersect({Vector3d(0.1, 0, 5), -Vector3d::UnitZ()});
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->part, 2);
  EXPECT_NEAR(hit->t, 4.0, 1e-12);
}

TEST(ConeSurface, DistanceIsExactAlongTheNormal) {
  const ConeSurface cone = Make();
  const Vector3d n = Vector3d(1, 0, 0.25).normalized();
  const Vector3d on(0.375, 0, 0.5);
  EXPECT_NEAR(cone.Distance(on), 0.0, 1e-12);
  EXPECT_NEAR(cone.Distance(on + 0.07 * n), 0.07, 1e-12);
  EXPECT_NEAR(cone.Distance(on - 0.05 * n), 0.05, 1e-12);
  // Beyond the small end, next to the rim: distance to the rim circle.
  EXPECT_NEAR(cone.Distance({0.25, 0, 1.3}), 0.3, 1e-12);
  EXPECT_NEAR(Make(true).Distance({0.1, 0, 1.3}), 0.3, 1e-12);
}

TEST(ConeSurface, IntersectAgreesWithSphereTracing) {
  const auto expanding = ConeSurface::Create({1, -1, 0}, Vector3d(0.3, 1, -0.2), 0.8, 0.1, 0.3, true, false).value();
  testing::ExpectIntersectMatchesSphereTrace(expanding, 21, 3000);
  testing::ExpectIntersectMatchesSphereTrace(Make(true), 22, 3000);
}

TEST(ConeSurface, SamplesAreOnTheSurfaceAndUniformByArea) {
  const ConeSurface cone = Make();
  Rng rng(4);
  std::vector<SurfaceSample> samples;
  cone.SampleSurface(rng, 50000.0, samples);
  testing::ExpectSamplesOnSurface(cone, samples);
  // Axial bins: expected count proportional to the mean radius in each bin.
  const int bins = 10;
  std::vector<double> observed(bins, 0.0), expected(bins, 0.0);
  double sum = 0;
  for (int i = 0; i < bins; ++i) sum += expected[i] = 0.5 - 0.25 * (i + 0.5) / bins;
  for (auto& e : expected) e *= static_cast<double>(samples.size()) / sum;
  for (const auto& p : samples) ++observed[std::min(bins - 1, static_cast<int>(p.position.z() * bins))];
  testing::ExpectChiSquareUniform(observed, expected);
}

TEST(ConeSurface, RejectsDegenerateParameters) {
  EXPECT_EQ(ConeSurface::Create({0, 0, 0}, Vector3d::UnitZ(), 1.0, 0.0, 0.2).error().code,
            ErrorCode::kInvalidArgument);
  EXPECT_FALSE(ConeSurface::Create({0, 0, 0}, Vector3d::UnitZ(), 0.0, 0.1, 0.2).ok());
  EXPECT_FALSE(ConeSurface::Create({0, 0, 0}, Vector3d::Zero(), 1.0, 0.1, 0.2).ok());
}

}  // namespace
}  // namespace asbuilt::synth
