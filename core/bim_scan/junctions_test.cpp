#include "core/bim_scan/junctions.h"

#include <gtest/gtest.h>

#include <cmath>

namespace asbuilt::bim_scan {
namespace {

using Eigen::Vector3d;

StraightPiece Pipe(const Vector3d& a, const Vector3d& b, double radius) {
  StraightPiece p;
  p.point = a;
  p.direction = (b - a).normalized();
  p.radius = radius;
  p.t0 = 0.0;
  p.t1 = (b - a).norm();
  p.coverage = 1.0;
  return p;
}

StraightPiece Duct(const Vector3d& a, const Vector3d& b, double width, double height) {
  StraightPiece p = Pipe(a, b, 0.0);
  p.kind = bim::DesignKind::kDuctSegment;
  p.width_axis = Vector3d::UnitZ().cross(p.direction).normalized();
  p.width = width;
  p.height = height;
  return p;
}

constexpr double kTol = 0.006;

TEST(Junctions, LongRadiusElbowFromTwoPerpendicularPipesWithoutADesign) {
  // NPS 4 (OD 114.3 mm): B16.9 LR radius 152.4 mm; the legs stop 3 cm into the bend.
  const double r = 0.05715, bend = 0.1524;
  std::vector<StraightPiece> pieces = {Pipe({0, 0, 0}, {1.0 - bend + 0.03, 0, 0}, r),
                                       Pipe({1.0, 2.0, 0}, {1.0, bend - 0.03, 0}, r)};
  const auto j = FindJunctions(pieces, MepPriors{}, kTol);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0].kind, bim::FittingKind::kElbow);
  EXPECT_LT((j[0].centre - Vector3d(1.0, 0, 0)).norm(), 1e-9);
  EXPECT_FALSE(j[0].from_design);
  ASSERT_EQ(j[0].leg_offsets.size(), 2u);
  EXPECT_NEAR(j[0].leg_offsets[0], bend, 1e-4);  // R tan(45 deg)
  // Both legs trimmed back to the bend's ends.
  EXPECT_NEAR(pieces[0].At(pieces[0].t1).x(), 1.0 - bend, 1e-4);
  EXPECT_NEAR(pieces[1].At(pieces[1].t1).y(), bend, 1e-4);
}

TEST(Junctions, TeeSplitsTheRunAndUsesTheDesignsPortDistances) {
  const double r = 0.0841;
  std::vector<StraightPiece> pieces = {Pipe({0, 0, 0}, {3, 0, 0}, r),     // the run, through the tee
                                       Pipe({1.5, 1.2, 0}, {1.5, 0.0, 0}, r)};  // branch, fit down to the run axis
  MepPriors priors;
  FittingPrior tee;
  tee.kind = bim::FittingKind::kTee;
  tee.centre = Vector3d(1.55, 0.04, 0);  // the design's tee, 6 cm off
  tee.main_half = r;
  tee.port_offsets = {Vector3d(-0.141, 0, 0), Vector3d(0.141, 0, 0), Vector3d(0, 0.141, 0)};
  priors.fittings.push_back(tee);
  const auto j = FindJunctions(pieces, priors, kTol);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0].kind, bim::FittingKind::kTee);
  EXPECT_TRUE(j[0].from_design);
  EXPECT_LT((j[0].centre - Vector3d(1.5, 0, 0)).norm(), 1e-9);  // from the points, not the design
  ASSERT_EQ(j[0].pieces.size(), 3u);
  ASSERT_EQ(pieces.size(), 3u);  // the run split in two
  const StraightPiece& left = pieces[static_cast<size_t>(j[0].pieces[0])];
  const StraightPiece& right = pieces[static_cast<size_t>(j[0].pieces[1])];
  const StraightPiece& branch = pieces[static_cast<size_t>(j[0].pieces[2])];
  EXPECT_NEAR(left.At(left.t1).x(), 1.5 - 0.141, 1e-9);
  EXPECT_NEAR(right.At(right.t0).x(), 1.5 + 0.141, 1e-9);
  EXPECT_NEAR(branch.At(branch.t1).y(), 0.141, 1e-9);
  EXPECT_NEAR(left.At(left.t0).x(), 0.0, 1e-9);
  EXPECT_NEAR(right.At(right.t1).x(), 3.0, 1e-9);
}

TEST(Junctions, ReducerBetweenCoaxialPipesOfTwoSizes) {
  std::vector<StraightPiece> pieces = {Pipe({0, 0, 0}, {1.0, 0, 0}, 0.0841), Pipe({1.134, 0, 0}, {2.2, 0, 0}, 0.0571)};
  const auto j = FindJunctions(pieces, MepPriors{}, kTol);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0].kind, bim::FittingKind::kReducer);
  EXPECT_NEAR(j[0].centre.x(), 1.067, 1e-9);
  // No design: the legs stay where they were seen.
  EXPECT_NEAR(pieces[0].At(pieces[0].t1).x(), 1.0, 1e-9);
  EXPECT_NEAR(pieces[1].At(pieces[1].t0).x(), 1.134, 1e-9);
}

TEST(Junctions, ShadowedPiecesOfOneRunMergeAndParallelRunsDoNot) {
  std::vector<StraightPiece> pieces = {Pipe({0, 0, 0}, {1.0, 0, 0}, 0.05), Pipe({1.6, 0.002, 0}, {3.0, 0.002, 0}, 0.05),
                                       Pipe({0, 0.3, 0}, {3.0, 0.3, 0}, 0.05)};
  const auto j = FindJunctions(pieces, MepPriors{}, kTol);
  EXPECT_TRUE(j.empty());
  int alive = 0;
  for (const StraightPiece& p : pieces) alive += p.t1 - p.t0 > 0.02 ? 1 : 0;
  EXPECT_EQ(alive, 2);
  EXPECT_NEAR(pieces[0].Length(), 3.0, 1e-3);
}

TEST(Junctions, SquareDuctElbowWhoseOuterFacesRunToTheCorner) {
  // 500 x 300 duct: leg A along +x seen to x = 5.5 (its outer face reaches
  // the corner), leg B along -y from y = 4.75.
  std::vector<StraightPiece> pieces = {Duct({1.0, 4.5, 2.5}, {5.5, 4.5, 2.5}, 0.5, 0.3),
                                       Duct({5.25, 4.75, 2.5}, {5.25, 3.0, 2.5}, 0.5, 0.3)};
  const auto j = FindJunctions(pieces, MepPriors{}, kTol);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0].kind, bim::FittingKind::kElbow);  // not a tee: B's face passes A's axis by only half A's width
  EXPECT_LT((j[0].centre - Vector3d(5.25, 4.5, 2.5)).norm(), 1e-9);
  EXPECT_NEAR(pieces[0].At(pieces[0].t1).x(), 5.0, 1e-9);
  EXPECT_NEAR(pieces[1].At(pieces[1].t0).y(), 4.25, 1e-9);
}

TEST(Junctions, CrossingPipesAtDifferentHeightsAreNoFitting) {
  std::vector<StraightPiece> pieces = {Pipe({0, 0, 0}, {3, 0, 0}, 0.05), Pipe({1.5, -1.5, 0.2}, {1.5, 1.5, 0.2}, 0.05),
                                       Pipe({1.0, 0.5, 0.0}, {1.0, 0.16, 0.0}, 0.02)};
  // The third ends beside the first, but its axis passes 12 cm above the
  // run's: a pipe passing by, not a branch.
  pieces[2].point.z() = 0.12;
  const auto j = FindJunctions(pieces, MepPriors{}, kTol);
  EXPECT_TRUE(j.empty());
}

}  // namespace
}  // namespace asbuilt::bim_scan
