#include "core/fitting/local_surface.h"

#include <gtest/gtest.h>

#include <limits>
#include <numbers>

#include "core/fitting/cylinder.h"
#include "core/fitting/fitting_test_scenes.h"

namespace asbuilt {
namespace {

using namespace fitting_testing;
constexpr double kPi = std::numbers::pi;

CloudScale Scale(const SampleSpec& s) { return {s.spacing, s.noise, 1000}; }

TEST(LocalSurfaceTest, CylinderSeenFromOneSideHasOneCurvatureAlongTheSection) {
  SampleSpec spec{0.004, 0.001, 0.0, 3};
  const Eigen::Vector3d dir = Eigen::Vector3d(1, 0.3, 0.2).normalized();
  const double r = 0.1;
  const auto pts = CylinderPoints({1, 2, 3}, dir, r, 0.6, 0.0, kPi, spec);
  const KdTree tree(pts);
  const Eigen::Vector3d x = dir.unitOrthogonal(), y = dir.cross(x);
  const Eigen::Vector3d pick = Eigen::Vector3d(1, 2, 3) + r * (std::cos(1.2) * x + std::sin(1.2) * y);
  auto s = FitLocalSurface(tree, pick, Scale(spec));
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  ASSERT_TRUE(s->has_fit());
  const CurvatureFit& f = s->fit();
  EXPECT_GE(s->fits.size(), 2u);
  // The quadric's curvature across a cylinder is 1/r within 25 % (a parabola
  // over up to 0.9 r overestimates it: a weak cue, the circle fit measures
  // the radius), and the least-curvature direction is the axis within 3 deg.
  EXPECT_NEAR(std::abs(f.k1), 1.0 / r, 2.5) << "radius " << f.radius;
  EXPECT_LT(std::abs(f.k2), 4 * f.sigma_k2 + 0.5);
  EXPECT_LT(AxisAngleDeg(f.dir2, dir), 3.0);
  EXPECT_GT(std::abs(f.k1) / f.sigma_k1, 10.0);
  EXPECT_NEAR(f.rms, spec.noise, 0.5 * spec.noise);
  // The normal points away from the axis (up to sign) and the foot is on the surface.
  EXPECT_LT(AxisAngleDeg(f.normal, (pick - Eigen::Vector3d(1, 2, 3)) - (pick - Eigen::Vector3d(1, 2, 3)).dot(dir) * dir), 3.0);
  EXPECT_NEAR(DistanceToAxis(Cylinder{{1, 2, 3}, dir, r}, f.foot), r, 0.002);
}

TEST(LocalSurfaceTest, PlaneCurvatureIsInsignificant) {
  SampleSpec spec{0.005, 0.002, 0.0, 4};
  const auto pts = PlanePoints({0, 0, 0}, Eigen::Vector3d(0.2, 1, 0.1).normalized(), 0.6, spec);
  const KdTree tree(pts);
  auto s = FitLocalSurface(tree, {0.01, 0.0, 0.02}, Scale(spec));
  ASSERT_TRUE(s.ok());
  ASSERT_TRUE(s->has_fit());
  EXPECT_LT(std::abs(s->fit().k1), 4 * s->fit().sigma_k1);
  EXPECT_GT(s->fit().radius, 0.1);  // a plane stays fair at large radii
}

TEST(LocalSurfaceTest, TorusIsDoublyCurved) {
  SampleSpec spec{0.003, 0.0005, 0.0, 5};
  // Outer equator of a torus R = 0.15, r = 0.06: curvatures 1/r and 1/(R + r).
  const auto pts = TorusPoints({0, 0, 0}, 0.15, 0.06, -0.8, 0.8, -1.2, 1.2, spec);
  const KdTree tree(pts);
  auto s = FitLocalSurface(tree, {0.21, 0.0, 0.0}, Scale(spec));
  ASSERT_TRUE(s.ok());
  ASSERT_TRUE(s->has_fit());
  EXPECT_NEAR(std::abs(s->fit().k1), 1 / 0.06, 2.0);
  EXPECT_NEAR(std::abs(s->fit().k2), 1 / 0.21, 1.0);
  EXPECT_GT(std::abs(s->fit().k2) / s->fit().sigma_k2, 5.0);
}

TEST(LocalSurfaceTest, EmptySpaceHasNoFit) {
  SampleSpec spec;
  const auto pts = PlanePoints({0, 0, 0}, Eigen::Vector3d::UnitZ(), 0.2, spec);
  const KdTree tree(pts);
  auto s = FitLocalSurface(tree, {5, 5, 5}, Scale(spec));
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE(s->has_fit());
  EXPECT_EQ(s->nearest_points, 0u);
}

TEST(LocalSurfaceTest, BadInputIsATypedError) {
  SampleSpec spec;
  const auto pts = PlanePoints({0, 0, 0}, Eigen::Vector3d::UnitZ(), 0.2, spec);
  const KdTree tree(pts);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto a = FitLocalSurface(tree, {nan, 0, 0}, Scale(spec));
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(a.error().message.find("pick"), std::string::npos);
  auto b = FitLocalSurface(tree, {0, 0, 0}, CloudScale{0.0, 0.001, 0});
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().code, ErrorCode::kInvalidArgument);
  LocalSurfaceOptions o;
  o.scales = 0;
  EXPECT_FALSE(FitLocalSurface(tree, {0, 0, 0}, Scale(spec), o).ok());
  // Collinear points: the quadric is rank-deficient, no valid fit, no crash.
  std::vector<Eigen::Vector3f> line;
  for (int i = 0; i < 100; ++i) line.emplace_back(0.001f * static_cast<float>(i), 0.f, 0.f);
  const KdTree line_tree(line);
  auto c = FitLocalSurface(line_tree, {0.05, 0, 0}, Scale(spec));
  ASSERT_TRUE(c.ok());
  EXPECT_FALSE(c->has_fit());
}

}  // namespace
}  // namespace asbuilt
