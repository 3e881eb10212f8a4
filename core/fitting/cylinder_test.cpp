#include "core/fitting/cylinder.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/fitting/fit_verdict.h"

namespace asbuilt {
namespace {

TEST(CylinderTest, DistancesAndParameters) {
  Cylinder c{{1, 2, 3}, Eigen::Vector3d(1, 1, 0).normalized(), 0.5};
  const Eigen::Vector3d side = Eigen::Vector3d(1, -1, 0).normalized();
  const Eigen::Vector3d p = c.point + 2.0 * c.direction + 0.8 * side;
  EXPECT_NEAR(AxisParameter(c, p), 2.0, 1e-12);
  EXPECT_NEAR(DistanceToAxis(c, p), 0.8, 1e-12);
  EXPECT_NEAR(SignedSurfaceDistance(c, p), 0.3, 1e-12);
  EXPECT_NEAR(SignedSurfaceDistance(c, c.point), -0.5, 1e-12);
  EXPECT_TRUE(AxisPoint(c, 2.0).isApprox(c.point + 2.0 * c.direction));
}

TEST(CylinderTest, AxisAngleIsSignFreeAndPreciseForSmallAngles) {
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(AxisAngleDeg(z, -z), 0.0, 1e-12);
  EXPECT_NEAR(AxisAngleDeg(z, Eigen::Vector3d::UnitX()), 90.0, 1e-12);
  const double small = 1e-4 * 3.14159265358979323846 / 180.0;  // 1e-4 deg
  const Eigen::Vector3d tilted(std::sin(small), 0, -std::cos(small));
  EXPECT_NEAR(AxisAngleDeg(z, tilted), 1e-4, 1e-10);
  EXPECT_NEAR(AxisAngleDeg(z, Eigen::Vector3d(1, 0, 1) * 7.0), 45.0, 1e-12);
  EXPECT_DOUBLE_EQ(AxisAngleDeg(z, Eigen::Vector3d::Zero()), 90.0);
}

TEST(FitVerdictTest, PrefixesTellRefusedFromFlagged) {
  EXPECT_TRUE(FitVerdict::Pipe().confident);
  const FitVerdict r = FitVerdict::Refused("planar");
  EXPECT_EQ(r.reason, "refused: planar");
  EXPECT_TRUE(r.refused());
  EXPECT_FALSE(r.flagged());
  const FitVerdict f = FitVerdict::Flagged("unstable curvature");
  EXPECT_TRUE(f.flagged());
  EXPECT_FALSE(f.confident);
  EXPECT_STREQ(SurfaceKindName(SurfaceKind::kCylinder), "cylinder");
}

}  // namespace
}  // namespace asbuilt
