#include "core/fitting/auto_primitives.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <set>

namespace asbuilt {
namespace {

using Eigen::Vector3d;

// A point of the cylinder at angle a and axis parameter t, and its normal.
void OnCylinder(const Cylinder& c, double a, double t, Vector3d& p, Vector3d& n) {
  const Vector3d u = c.direction.unitOrthogonal(), v = c.direction.cross(u);
  n = std::cos(a) * u + std::sin(a) * v;
  p = c.point + t * c.direction + c.radius * n;
}

TEST(AutoPrimitives, CylinderFromTwoOrientedPointsIsExact) {
  const Cylinder truth{Vector3d(1, -2, 3), Vector3d(0.3, 0.2, 1).normalized(), 0.0842};
  Vector3d p1, n1, p2, n2;
  OnCylinder(truth, 0.3, -0.4, p1, n1);
  OnCylinder(truth, 1.9, 0.7, p2, n2);
  // Normals may point either way.
  auto c = CylinderFromOrientedPoints(p1, -2.0 * n1, p2, n2, 5.0, 0.001);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->radius, truth.radius, 1e-9);
  EXPECT_LT(AxisAngleDeg(c->direction, truth.direction), 1e-6);
  EXPECT_LT(DistanceToAxis(truth, c->point), 1e-9);
  EXPECT_NEAR(c->direction.norm(), 1.0, 1e-12);
}

TEST(AutoPrimitives, ParallelNormalsOrUnequalRadiiGiveNoCylinder) {
  const Cylinder truth{Vector3d::Zero(), Vector3d::UnitX(), 0.05};
  Vector3d p1, n1, p2, n2;
  OnCylinder(truth, 0.5, 0.0, p1, n1);
  OnCylinder(truth, 0.5, 1.0, p2, n2);  // same generator: normals parallel
  EXPECT_FALSE(CylinderFromOrientedPoints(p1, n1, p2, n2, 5.0, 0.001).has_value());
  OnCylinder(truth, 1.5, 1.0, p2, n2);
  p2 += 0.01 * n2;  // 1 cm off the surface: the two distances differ by 1 cm
  EXPECT_FALSE(CylinderFromOrientedPoints(p1, n1, p2, n2, 5.0, 0.005).has_value());
  EXPECT_TRUE(CylinderFromOrientedPoints(p1, n1, p2, n2, 5.0, 0.02).has_value());
  EXPECT_FALSE(CylinderFromOrientedPoints(p1, Vector3d::Zero(), p2, n2, 5.0, 0.02).has_value());
  EXPECT_FALSE(CylinderFromOrientedPoints(Vector3d(NAN, 0, 0), n1, p2, n2, 5.0, 0.02).has_value());
}

TEST(AutoPrimitives, PlaneFromThreePoints) {
  auto p = PlaneFromPoints(Vector3d(0, 0, 1), Vector3d(1, 0, 1), Vector3d(0, 1, 1));
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(std::abs(p->normal.z()), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(p->SignedDistance(Vector3d(5, 7, 3))), 2.0, 1e-12);
  EXPECT_FALSE(PlaneFromPoints(Vector3d(0, 0, 0), Vector3d(1, 1, 1), Vector3d(2, 2, 2)).has_value());
  EXPECT_FALSE(PlaneFromPoints(Vector3d(0, 0, 0), Vector3d(0, 0, 0), Vector3d(0, 1, 0)).has_value());
}

TEST(AutoPrimitives, UnorientedAngle) {
  EXPECT_NEAR(UnorientedAngleDeg(Vector3d(0, 0, -1), Vector3d(0, 0, 2)), 0.0, 1e-9);
  EXPECT_NEAR(UnorientedAngleDeg(Vector3d(1, 0, 1), Vector3d(0, 0, 1)), 45.0, 1e-9);
  EXPECT_EQ(UnorientedAngleDeg(Vector3d::Zero(), Vector3d(0, 0, 1)), 90.0);
}

TEST(AutoPrimitives, SampleRngDependsOnlyOnSeedStreamAndCounter) {
  SampleRng a(7, 42), b(7, 42), c(7, 43), d(8, 42);
  std::set<uint64_t> distinct;
  for (int k = 0; k < 100; ++k) {
    const uint64_t x = a.Next();
    EXPECT_EQ(x, b.Next());
    distinct.insert(x);
    distinct.insert(c.Next());
    distinct.insert(d.Next());
  }
  EXPECT_EQ(distinct.size(), 300u);
  SampleRng r(1, 1);
  double sum = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double u = r.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    ASSERT_LT(r.Below(10), 10u);
    ASSERT_LE(r.InUnitBall().norm(), 1.0);
  }
  EXPECT_NEAR(sum / 20000, 0.5, 0.01);
}

}  // namespace
}  // namespace asbuilt
