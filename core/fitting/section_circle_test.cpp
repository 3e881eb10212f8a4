#include "core/fitting/section_circle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace asbuilt {
namespace {

std::vector<Eigen::Vector2d> Arc(const Eigen::Vector2d& c, double r, double a0, double a1, int n, double noise,
                                 double outliers, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise > 0 ? noise : 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < n; ++i) {
    const double a = a0 + (a1 - a0) * i / (n - 1);
    const double rr = r + (noise > 0 ? gauss(rng) : 0.0);
    pts.push_back(c + rr * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  const int extra = static_cast<int>(outliers * n);
  for (int i = 0; i < extra; ++i) pts.push_back(c + 1.5 * r * Eigen::Vector2d(u(rng), u(rng)));
  return pts;
}

TEST(SectionCircleTest, AlgebraicFitIsExactOnAPerfectArc) {
  const auto pts = Arc({500.25, -3.5}, 0.1143 / 2, 0.2, 2.0, 50, 0.0, 0.0, 1);
  auto c = FitCircleAlgebraic(pts);
  ASSERT_TRUE(c.ok()) << c.error().ToString();
  EXPECT_NEAR(c->radius, 0.1143 / 2, 1e-9);
  EXPECT_NEAR((c->centre - Eigen::Vector2d(500.25, -3.5)).norm(), 0.0, 1e-9);
}

TEST(SectionCircleTest, CeresAndGradientDescentAgreeOnNoisyHalfArcWithOutliers) {
  const double r = 0.0843, noise = 0.002;
  const Eigen::Vector2d truth(0.3, -0.2);
  const auto pts = Arc(truth, r, 0.0, std::numbers::pi, 400, noise, 0.1, 2);
  auto start = FitCircleAlgebraic(pts);
  ASSERT_TRUE(start.ok());
  CircleRefineOptions o;
  o.loss_scale = 3 * noise;
  auto lm = RefineCircleCeres(pts, *start, o);
  auto gd = RefineCircleGradient(pts, *start, o);
  ASSERT_TRUE(lm.ok()) << lm.error().ToString();
  ASSERT_TRUE(gd.ok()) << gd.error().ToString();
  // Ground truth: 400 points at 2 mm noise give the radius to ~0.3 mm; the
  // robust loss ignores the 10 % outliers (Kasa alone does not).
  EXPECT_NEAR(lm->circle.radius, r, 0.0008);
  EXPECT_NEAR((lm->circle.centre - truth).norm(), 0.0, 0.0015);
  // rms counts everything within 3 loss scales, a few near outliers too.
  EXPECT_GT(lm->rms, 0.8 * noise);
  EXPECT_LT(lm->rms, 1.5 * noise);
  EXPECT_GE(lm->inliers, 390u);
  // The two optimizers find the same minimum.
  EXPECT_NEAR(gd->circle.radius, lm->circle.radius, 1e-6 * r);
  EXPECT_NEAR((gd->circle.centre - lm->circle.centre).norm(), 0.0, 1e-6 * r);
  EXPECT_TRUE(lm->converged);
  EXPECT_TRUE(gd->converged);
  RecordProperty("ceres_iterations", lm->iterations);
  RecordProperty("gradient_iterations", gd->iterations);
  std::printf("iterations: ceres %d, gradient descent %d\n", lm->iterations, gd->iterations);
}

TEST(SectionCircleTest, DegenerateInputIsATypedError) {
  std::vector<Eigen::Vector2d> line;
  for (int i = 0; i < 20; ++i) line.emplace_back(0.01 * i, 0.02 * i + 1.0);
  auto a = FitCircleAlgebraic(line);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.error().code, ErrorCode::kDegenerate);
  EXPECT_NE(a.error().message.find("collinear"), std::string::npos);
  std::vector<Eigen::Vector2d> two = {{0, 0}, {1, 0}};
  EXPECT_EQ(FitCircleAlgebraic(two).error().code, ErrorCode::kDegenerate);
  std::vector<Eigen::Vector2d> same(10, Eigen::Vector2d(1, 1));
  EXPECT_EQ(FitCircleAlgebraic(same).error().code, ErrorCode::kDegenerate);
  std::vector<Eigen::Vector2d> nan = {{0, 0}, {1, 0}, {0, std::numeric_limits<double>::quiet_NaN()}};
  EXPECT_EQ(FitCircleAlgebraic(nan).error().code, ErrorCode::kInvalidArgument);
  const auto pts = Arc({0, 0}, 1, 0, 1, 10, 0, 0, 3);
  CircleRefineOptions bad;
  EXPECT_EQ(RefineCircleCeres(pts, {{0, 0}, 1}, bad).error().code, ErrorCode::kInvalidArgument);
  bad.loss_scale = 0.01;
  EXPECT_EQ(RefineCircleGradient(pts, {{0, 0}, -1}, bad).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(RefineCircleCeres(two, {{0, 0}, 1}, bad).error().code, ErrorCode::kDegenerate);
}

TEST(SectionCircleTest, FrameProjectsAndLifts) {
  const SectionFrame f = SectionFrame::Make({1, 2, 3}, {0, 0, 2});
  const Eigen::Vector3d p(1.5, 2.25, 7);
  const Eigen::Vector2d q = f.Project(p);
  EXPECT_NEAR((f.Lift(q) - Eigen::Vector3d(1.5, 2.25, 3)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(f.u.dot(f.axis), 0.0, 1e-12);
}

}  // namespace
}  // namespace asbuilt
