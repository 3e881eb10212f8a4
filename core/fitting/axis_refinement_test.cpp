#include "core/fitting/axis_refinement.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <limits>
#include <numbers>

#include "core/fitting/cylinder.h"
#include "core/fitting/fitting_test_scenes.h"

namespace asbuilt {
namespace {

using namespace fitting_testing;

Eigen::Vector3d Tilt(const Eigen::Vector3d& axis, double deg) {
  return Eigen::AngleAxisd(deg * std::numbers::pi / 180, axis.unitOrthogonal()) * axis;
}

TEST(AxisRefinementTest, GaussMapRecoversTheAxisFromATiltedStart) {
  SampleSpec spec{0.004, 0.002, 0.1, 21};
  const Eigen::Vector3d dir = Eigen::Vector3d(0.2, 1, -0.1).normalized();
  const double r = 0.08;
  const auto pts = CylinderPoints({0, 0, 0}, dir, r, 1.0, 0.2, 0.2 + std::numbers::pi, spec);
  const KdTree tree(pts);
  const Eigen::Vector3d x = dir.unitOrthogonal(), y = dir.cross(x);
  const Eigen::Vector3d origin = r * (std::cos(1.7) * x + std::sin(1.7) * y);
  AxisRefinementOptions o;
  o.band_width = 0.08;
  o.radius_bound = 2.5 * r;
  o.normal_radius = 0.02;
  auto a = RefineAxis(tree, {}, origin, Tilt(dir, 8.0), o);
  ASSERT_TRUE(a.ok()) << a.error().ToString();
  EXPECT_LT(AxisAngleDeg(a->axis, dir), 0.3);
  EXPECT_TRUE(a->converged);
  EXPECT_GT(a->iterations, 1);
  EXPECT_LT(a->eigen_ratio, 0.05);
  EXPECT_GT(a->band.size(), 300u);
}

TEST(AxisRefinementTest, UsesTheCloudNormalsWhenGiven) {
  SampleSpec spec{0.005, 0.0, 0.0, 22};
  const Eigen::Vector3d dir = Eigen::Vector3d::UnitX();
  const auto pts = CylinderPoints({0, 0, 0}, dir, 0.2, 1.0, 0.0, 2.0, spec);
  std::vector<Eigen::Vector3f> normals;
  for (const auto& p : pts) normals.push_back(Eigen::Vector3f(0, p.y(), p.z()).normalized());
  const KdTree tree(pts);
  AxisRefinementOptions o;
  o.band_width = 0.1;
  o.radius_bound = 0.5;
  auto a = RefineAxis(tree, normals, {0, 0.2, 0}, Tilt(dir, 20.0), o);
  ASSERT_TRUE(a.ok()) << a.error().ToString();
  EXPECT_LT(AxisAngleDeg(a->axis, dir), 1e-3);  // exact normals: exact axis
}

TEST(AxisRefinementTest, BadInputIsATypedError) {
  SampleSpec spec;
  const auto pts = PlanePoints({0, 0, 0}, Eigen::Vector3d::UnitZ(), 0.2, spec);
  const KdTree tree(pts);
  AxisRefinementOptions o;
  o.band_width = 0.05;
  o.radius_bound = 0.2;
  o.normal_radius = 0.02;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(RefineAxis(tree, {}, {nan, 0, 0}, {1, 0, 0}, o).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(RefineAxis(tree, {}, {0, 0, 0}, {0, 0, 0}, o).error().code, ErrorCode::kInvalidArgument);
  auto empty = RefineAxis(tree, {}, {5, 5, 5}, {1, 0, 0}, o);
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().code, ErrorCode::kDegenerate);
  AxisRefinementOptions no_radius = o;
  no_radius.normal_radius = 0;
  EXPECT_EQ(RefineAxis(tree, {}, {0, 0, 0}, {1, 0, 0}, no_radius).error().code, ErrorCode::kInvalidArgument);
  std::vector<Eigen::Vector3f> wrong(3);
  EXPECT_EQ(RefineAxis(tree, wrong, {0, 0, 0}, {1, 0, 0}, o).error().code, ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace asbuilt
