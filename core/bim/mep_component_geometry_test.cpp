#include "core/bim/mep_component_geometry.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace asbuilt::bim {
namespace {

using Eigen::Vector3d;

DesignComponent RoundElbow(double angle) {
  DesignComponent c;
  c.kind = DesignKind::kPipeFitting;
  c.fitting = FittingKind::kElbow;
  c.section.shape = SectionShape::kRound;
  c.section.radius = 0.05;
  c.bend_radius = 0.15;
  // Flow along +x into the bend, out turned by `angle` towards +y.
  const Vector3d corner(10, 20, 3);
  const double leg = c.bend_radius * std::tan(0.5 * angle);
  const Vector3d out(std::cos(angle), std::sin(angle), 0);
  c.start = c.end = corner;
  c.ports = {{0, "", corner - leg * Vector3d::UnitX(), -Vector3d::UnitX()}, {0, "", corner + leg * out, out}};
  return c;
}

TEST(MepComponentGeometry, RoundElbowArcEndsOnBothPortsTangentially) {
  for (double angle : {std::numbers::pi / 2, std::numbers::pi / 4, 1.0}) {
    const DesignComponent c = RoundElbow(angle);
    auto solids = SolidsOf(c);
    ASSERT_TRUE(solids.ok()) << solids.error().ToString();
    ASSERT_EQ(solids->bends.size(), 1u);
    const BendPiece& b = solids->bends[0];
    EXPECT_NEAR(b.angle, angle, 1e-12);
    EXPECT_NEAR(b.bend_radius, 0.15, 1e-12);
    // Rotating the start point about the axis by the sweep lands on port 1.
    const Eigen::AngleAxisd turn(b.angle, b.axis);
    const Vector3d end = b.centre + turn * (b.start - b.centre);
    EXPECT_LT((end - c.ports[1].position).norm(), 1e-9);
    EXPECT_LT((turn * b.start_tangent - c.ports[1].direction).norm(), 1e-9);
    // Points on the tube at mid-sweep are on the surface; the centre line is r away.
    const Eigen::AngleAxisd half(0.5 * b.angle, b.axis);
    const Vector3d mid = b.centre + half * (b.start - b.centre);
    EXPECT_NEAR(DistanceToSolids(*solids, mid), 0.05, 1e-12);
    EXPECT_NEAR(DistanceToSolids(*solids, mid + 0.05 * b.axis), 0.0, 1e-12);
    EXPECT_NEAR(DistanceToSolids(*solids, mid + 0.08 * b.axis), 0.03, 1e-12);
  }
}

TEST(MepComponentGeometry, ElbowWithoutRadiusTakesItFromThePortChord) {
  DesignComponent c = RoundElbow(std::numbers::pi / 2);
  c.bend_radius = 0.0;
  auto solids = SolidsOf(c);
  ASSERT_TRUE(solids.ok());
  EXPECT_NEAR(solids->bends[0].bend_radius, 0.15, 1e-12);
}

TEST(MepComponentGeometry, MitredDuctElbowBoxesCloseTheOuterCorner) {
  DesignComponent c;
  c.kind = DesignKind::kDuctFitting;
  c.fitting = FittingKind::kElbow;
  c.section.shape = SectionShape::kRectangular;
  c.section.width = 0.6;
  c.section.height = 0.3;
  const Vector3d k(5, 5, 3);
  c.start = c.end = k;
  c.ports = {{0, "", k - Vector3d(0.4, 0, 0), -Vector3d::UnitX()}, {0, "", k + Vector3d(0, 0.4, 0), Vector3d::UnitY()}};
  auto solids = SolidsOf(c);
  ASSERT_TRUE(solids.ok()) << solids.error().ToString();
  ASSERT_EQ(solids->straights.size(), 2u);
  // The outer corner (away from the turn) and the top face are on the surface.
  EXPECT_NEAR(DistanceToSolids(*solids, k + Vector3d(0.3, -0.3, 0.0)), 0.0, 1e-12);
  EXPECT_NEAR(DistanceToSolids(*solids, k + Vector3d(0.0, 0.2, 0.15)), 0.0, 1e-12);
  EXPECT_NEAR(DistanceToSolids(*solids, k + Vector3d(-0.2, 0.0, 0.25)), 0.1, 1e-12);
  // The second leg keeps the duct's height vertical.
  EXPECT_LT((solids->straights[1].height_axis - Vector3d::UnitZ()).norm(), 1e-12);
}

TEST(MepComponentGeometry, FrustumDistanceIsToTheSlantedSide) {
  DesignComponent c;
  c.fitting = FittingKind::kReducer;
  c.kind = DesignKind::kPipeFitting;
  c.section.shape = c.section2.shape = SectionShape::kRound;
  c.section.radius = 0.1;
  c.section2.radius = 0.05;
  c.ports = {{0, "", Vector3d(0, 0, 0), -Vector3d::UnitX()}, {0, "", Vector3d(0.2, 0, 0), Vector3d::UnitX()}};
  auto solids = SolidsOf(c);
  ASSERT_TRUE(solids.ok());
  EXPECT_NEAR(DistanceToSolids(*solids, Vector3d(0.1, 0.075, 0)), 0.0, 1e-12);
  EXPECT_NEAR(DistanceToSolids(*solids, Vector3d(0.1, 0, 0.075)), 0.0, 1e-12);
}

TEST(MepComponentGeometry, RefusesComponentsWithoutASolid) {
  DesignComponent c = RoundElbow(std::numbers::pi / 2);
  c.guid = "2abc";
  c.ports[1].direction = -c.ports[0].direction;
  auto r = SolidsOf(c);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("'2abc': elbow ports are parallel"), std::string::npos);
  c = RoundElbow(std::numbers::pi / 2);
  c.section.shape = SectionShape::kUnknown;
  EXPECT_FALSE(SolidsOf(c).ok());
  c = RoundElbow(std::numbers::pi / 2);
  c.bend_radius = 0.01;  // tighter than the tube
  EXPECT_FALSE(SolidsOf(c).ok());
  c = RoundElbow(std::numbers::pi / 2);
  c.fitting = FittingKind::kOther;
  EXPECT_FALSE(SolidsOf(c).ok());
  c.fitting = FittingKind::kNone;
  c.start = c.end;
  EXPECT_FALSE(SolidsOf(c).ok());
}

}  // namespace
}  // namespace asbuilt::bim
