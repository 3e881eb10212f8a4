// The robust section start on what a rack's band holds: the clicked pipe's
// short arc seen from below, the neighbouring pipe's arc a few cm away, a
// wall line behind and scattered outliers.
#include "core/fitting/section_circle_ransac.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace asbuilt {
namespace {

constexpr double kPi = std::numbers::pi;

struct Section {
  std::vector<Eigen::Vector2d> points, normals;
};

void AddArc(Section& s, const Eigen::Vector2d& centre, double r, double a0, double a1, int n, double noise,
            std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, noise);
  for (int i = 0; i < n; ++i) {
    const double a = a0 + (a1 - a0) * i / (n - 1);
    const Eigen::Vector2d radial(std::cos(a), std::sin(a));
    s.points.push_back(centre + (r + g(rng)) * radial);
    s.normals.push_back((radial + Eigen::Vector2d(g(rng), g(rng)) * 3.0).normalized());
  }
}

// The clicked pipe (r 50 mm at the origin, seen over 70 degrees from below),
// its neighbour (r 80 mm, 14 cm away), a wall 12 cm above, outliers.
Section RackBand(uint64_t seed) {
  std::mt19937_64 rng(seed);
  Section s;
  AddArc(s, {0, 0}, 0.050, -kPi / 2 - 0.6, -kPi / 2 + 0.6, 25, 0.002, rng);
  AddArc(s, {0.14, 0.03}, 0.080, -kPi / 2 - 0.5, -kPi / 2 + 0.4, 40, 0.002, rng);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  for (int i = 0; i < 60; ++i) {
    s.points.emplace_back(u(rng), 0.12);
    s.normals.emplace_back(0.0, 1.0);
  }
  for (int i = 0; i < 15; ++i) {
    s.points.emplace_back(u(rng), u(rng));
    s.normals.emplace_back(std::cos(i), std::sin(i));
  }
  return s;
}

CircleRansacOptions Options() {
  CircleRansacOptions o;
  o.inlier_tolerance = 0.006;
  o.min_radius = 0.005;
  o.max_radius = 0.8;
  o.connect_gap = 0.03;
  o.normal_tolerance_deg = 20.0;
  return o;
}

TEST(CircleRansacThroughPick, FindsTheClickedPipesArcNotTheNeighboursOrTheWall) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const Section s = RackBand(seed);
    const Eigen::Vector2d pick = s.points[12];  // the bottom of the clicked pipe
    auto fit = FitCircleRansacThroughPick(s.points, s.normals, pick, Options());
    ASSERT_TRUE(fit.ok()) << fit.error().ToString();
    // The arc is the clicked pipe's: none of the neighbour's or the wall's points.
    EXPECT_GE(fit->inliers, 15u) << seed;
    for (uint32_t i : fit->inlier_indices) EXPECT_LT(i, 25u) << seed;
    EXPECT_GT(fit->arc_deg, 35.0);
    EXPECT_LT(fit->arc_deg, 85.0);
    // A circle through one noisy pick is a start; refined over its arc it
    // is the pipe's within what 25 points over 70 degrees can tell.
    std::vector<Eigen::Vector2d> arc;
    for (uint32_t i : fit->inlier_indices) arc.push_back(s.points[i]);
    CircleRefineOptions refine;
    refine.loss_scale = 0.006;
    auto refined = RefineCircleCeres(arc, fit->circle, refine);
    ASSERT_TRUE(refined.ok());
    EXPECT_NEAR(refined->circle.radius, 0.050, 0.012) << seed;
    EXPECT_LT(refined->circle.centre.norm(), 0.014) << seed;
  }
}

TEST(CircleRansacThroughPick, WithoutConnectivityTheNeighbourCanWin) {
  // Why the connectivity test exists: with it off, a larger circle through
  // the pick and the neighbour's arc scores at least as well on some bands.
  int wrong = 0;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const Section s = RackBand(seed);
    CircleRansacOptions o = Options();
    o.connect_gap = 0.0;
    o.normal_tolerance_deg = 90.0;
    auto fit = FitCircleRansacThroughPick(s.points, s.normals, s.points[12], o);
    ASSERT_TRUE(fit.ok());
    if (std::abs(fit->circle.radius - 0.050) > 0.008) ++wrong;
  }
  EXPECT_GE(wrong, 1);
}

TEST(CircleRansacThroughPick, IsDeterministicForASeed) {
  const Section s = RackBand(7);
  auto a = FitCircleRansacThroughPick(s.points, s.normals, s.points[12], Options());
  auto b = FitCircleRansacThroughPick(s.points, s.normals, s.points[12], Options());
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->circle.centre, b->circle.centre);
  EXPECT_EQ(a->circle.radius, b->circle.radius);
}

TEST(CircleRansacThroughPick, BadInputIsATypedError) {
  const Section s = RackBand(1);
  CircleRansacOptions o = Options();
  EXPECT_EQ(FitCircleRansacThroughPick({}, {}, {0, 0}, o).error().code, ErrorCode::kDegenerate);
  const Eigen::Vector2d nan(std::nan(""), 0.0);
  EXPECT_EQ(FitCircleRansacThroughPick(s.points, s.normals, nan, o).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(FitCircleRansacThroughPick(s.points, std::span(s.normals).first(3), s.points[0], o).error().code,
            ErrorCode::kInvalidArgument);
  o.inlier_tolerance = 0;
  EXPECT_EQ(FitCircleRansacThroughPick(s.points, s.normals, s.points[0], o).error().code, ErrorCode::kInvalidArgument);
  o = Options();
  o.max_radius = o.min_radius;
  EXPECT_EQ(FitCircleRansacThroughPick(s.points, s.normals, s.points[0], o).error().code, ErrorCode::kInvalidArgument);
  // Collinear points: no circle within the radius bounds passes the pick.
  std::vector<Eigen::Vector2d> line;
  for (int i = 0; i < 50; ++i) line.emplace_back(0.01 * i, 0.0);
  auto flat = FitCircleRansacThroughPick(line, {}, line[25], Options());
  if (flat.ok()) {
    EXPECT_GT(flat->circle.radius, 0.3);  // a flat band gives only huge circles
  } else {
    EXPECT_EQ(flat.error().code, ErrorCode::kDegenerate);
  }
}

}  // namespace
}  // namespace asbuilt
