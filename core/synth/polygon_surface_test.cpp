#include "core/synth/polygon_surface.h"

#include <gtest/gtest.h>

#include "core/synth/surface_test_util.h"

namespace asbuilt::synth {
namespace {

using Eigen::Vector3d;

// An L-shaped (non-convex) polygon in z = 0, rotated and shifted.
struct LShape {
  Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 0.5).normalized()).toRotationMatrix();
  Vector3d shift = Vector3d(3, -2, 1);
  Vector3d Map(double x, double y, double z = 0) const { return rotation * Vector3d(x, y, z) + shift; }
  PolygonSurface Make() const {
    return PolygonSurface::Create({Map(0, 0), Map(2, 0), Map(2, 1), Map(1, 1), Map(1, 2), Map(0, 2)}).value();
  }
};

TEST(PolygonSurface, PlaneFollowsTheVertexOrder) {
  const LShape l;
  const PolygonSurface p = l.Make();
  EXPECT_NEAR((p.normal() - l.rotation * Vector3d::UnitZ()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(p.normal().dot(l.Map(1.5, 0.5)) + p.offset(), 0.0, 1e-12);
  EXPECT_NEAR(p.Area(), 3.0, 1e-12);
}

TEST(PolygonSurface, RayHitsMatchAnalyticAnswers) {
  const LShape l;
  const PolygonSurface p = l.Make();
  const Vector3d down = -(l.rotation * Vector3d::UnitZ());
  auto hit = p.Intersect({l.Map(0.5, 1.5, 2.0), down});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 2.0, 1e-12);
  EXPECT_FALSE(p.Intersect({l.Map(1.5, 1.5, 2.0), down}));  // the notch
  EXPECT_FALSE(p.Intersect({l.Map(0.5, 1.5, 2.0), -down}));  // pointing away
  EXPECT_FALSE(p.Intersect({l.Map(0.5, 1.5, 2.0), l.rotation * Vector3d::UnitX()}));  // parallel
  // Two-sided: from below as well.
  hit = p.Intersect({l.Map(1.5, 0.5, -1.0), -down});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 1.0, 1e-12);
}

TEST(PolygonSurface, DistanceIsExactOnConstructedPoints) {
  const LShape l;
  const PolygonSurface p = l.Make();
  EXPECT_NEAR(p.Distance(l.Map(0.5, 0.5, 0.3)), 0.3, 1e-12);
  EXPECT_NEAR(p.Distance(l.Map(0.5, 0.5, -0.3)), 0.3, 1e-12);
  EXPECT_NEAR(p.Distance(l.Map(1.5, 1.5, 0.0)), 0.5, 1e-12);  // in the notch
  EXPECT_NEAR(p.Distance(l.Map(1.5, 1.5, 1.2)), 1.3, 1e-12);
  EXPECT_NEAR(p.Distance(l.Map(-0.3, -0.4, 0.0)), 0.5, 1e-12);  // off a corner
}

TEST(PolygonSurface, IntersectAgreesWithSphereTracing) {
  testing::ExpectIntersectMatchesSphereTrace(LShape().Make(), 41, 3000);
}

TEST(PolygonSurface, SamplesAreOnTheSurfaceAndUniformByArea) {
  const LShape l;
  const PolygonSurface p = l.Make();
  Rng rng(8);
  std::vector<SurfaceSample> samples;
  p.SampleSurface(rng, 4000.0, samples);
  EXPECT_NEAR(static_cast<double>(samples.size()), 12000.0, 1.0);
  testing::ExpectSamplesOnSurface(p, samples);
  // 0.5 m cells: 12 inside the L, equal areas.
  std::vector<double> observed(16, 0.0);
  const Eigen::Matrix3d inverse = l.rotation.transpose();
  for (const auto& s : samples) {
    const Vector3d q = inverse * (s.position - l.shift);
    ++observed[std::min(3, static_cast<int>(q.y() / 0.5)) * 4 + std::min(3, static_cast<int>(q.x() / 0.5))];
  }
  std::vector<double> in_l, expected;
  for (int cy = 0; cy < 4; ++cy) {
    for (int cx = 0; cx < 4; ++cx) {
      if (cx >= 2 && cy >= 2) {
        EXPECT_EQ(observed[cy * 4 + cx], 0.0);  // nothing in the notch
        continue;
      }
      in_l.push_back(observed[cy * 4 + cx]);
      expected.push_back(static_cast<double>(samples.size()) / 12);
    }
  }
  testing::ExpectChiSquareUniform(in_l, expected);
}

TEST(PolygonSurface, RejectsBadPolygons) {
  auto few = PolygonSurface::Create({{0, 0, 0}, {1, 0, 0}});
  ASSERT_FALSE(few.ok());
  EXPECT_EQ(few.error().code, ErrorCode::kInvalidArgument);
  auto bow_tie = PolygonSurface::Create({{0, 0, 0}, {3, 0, 0}, {0, 1, 0}, {1, 2, 0}});
  ASSERT_FALSE(bow_tie.ok());
  EXPECT_NE(bow_tie.error().message.find("cross"), std::string::npos);
  auto skew = PolygonSurface::Create({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.1}});
  ASSERT_FALSE(skew.ok());
  EXPECT_NE(skew.error().message.find("plane"), std::string::npos);
  EXPECT_FALSE(PolygonSurface::Create({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}).ok());  // collinear
  EXPECT_FALSE(PolygonSurface::Create({{0, 0, 0}, {1, 0, std::nan("")}, {0, 1, 0}}).ok());
}

}  // namespace
}  // namespace asbuilt::synth
