#include "core/segmentation/plane_fit.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>

namespace asbuilt {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3f;

// A 4 m x 1 m patch of the plane through `origin` with normal n, Gaussian noise along n.
std::vector<Vector3f> NoisyPatch(const Vector3d& n, const Vector3d& origin, double sigma, size_t count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0), v(-0.5, 0.5);
  std::normal_distribution<double> noise(0.0, sigma);
  const Vector3d a = n.unitOrthogonal(), b = n.cross(a);
  std::vector<Vector3f> points;
  for (size_t i = 0; i < count; ++i) points.push_back((origin + u(rng) * a + v(rng) * b + noise(rng) * n).cast<float>());
  return points;
}

TEST(PlaneFit, LeastSquaresErrorsMatchTheirPredictedSigmas) {
  const Vector3d n = Vector3d(0.2, -0.1, 1.0).normalized();
  const Vector3d origin(3.0, -2.0, 1.0);
  double tilt_sq = 0.0, offset_sq = 0.0, predicted_tilt = 0.0, predicted_offset = 0.0;
  constexpr int kTrials = 40;
  for (int t = 0; t < kTrials; ++t) {
    const auto points = NoisyPatch(n, origin, 0.005, 2000, 100 + t);
    auto fit = FitPlaneLeastSquares(points);
    ASSERT_TRUE(fit.ok());
    const Vector3d normal = fit->normal.dot(n) < 0 ? Vector3d(-fit->normal) : fit->normal;
    tilt_sq += std::pow(std::acos(std::min(1.0, normal.dot(n))), 2);
    offset_sq += std::pow(n.dot(fit->centroid - origin), 2);
    predicted_tilt += std::pow(fit->tilt1_sigma(), 2) + std::pow(fit->tilt2_sigma(), 2);
    predicted_offset += std::pow(fit->offset_sigma(), 2);
    EXPECT_NEAR(fit->rms, 0.005, 0.0005);
    EXPECT_EQ(fit->points, 2000u);
  }
  // Measured spread of the errors within 30 % of the model's.
  EXPECT_NEAR(std::sqrt(tilt_sq / predicted_tilt), 1.0, 0.3);
  EXPECT_NEAR(std::sqrt(offset_sq / predicted_offset), 1.0, 0.3);
}

TEST(PlaneFit, RansacIgnoresOutliersAndIsDeterministic) {
  const Vector3d n = Vector3d::UnitZ();
  auto points = NoisyPatch(n, Vector3d(0, 0, 2), 0.003, 3000, 7);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> junk(-2.0f, 2.0f);
  for (int i = 0; i < 2000; ++i) points.emplace_back(junk(rng), junk(rng), 2.0f + junk(rng));
  PlaneRansacOptions options;
  options.threshold = 0.01;
  auto fit = FitPlaneRansac(points, {}, options);
  ASSERT_TRUE(fit.ok());
  EXPECT_GT(std::abs(fit->plane.normal.z()), 0.99999);
  EXPECT_NEAR(std::abs(fit->plane.Distance(Vector3d::Zero())), 2.0, 0.001);
  EXPECT_GE(fit->inliers.size(), 3000u);
  EXPECT_LE(fit->inliers.size(), 3000u + 2000u / 100);  // junk within 1 cm: ~0.5 %
  auto again = FitPlaneRansac(points, {}, options);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->inliers, fit->inliers);
}

TEST(PlaneFit, DegenerateInputsAreTypedErrors) {
  std::vector<Vector3f> line;
  for (int i = 0; i < 10; ++i) line.emplace_back(0.1f * i, 0.0f, 0.0f);
  EXPECT_EQ(FitPlaneLeastSquares(line).error().code, ErrorCode::kDegenerate);
  EXPECT_EQ(FitPlaneLeastSquares(std::span<const Vector3f>(line.data(), 2)).error().code, ErrorCode::kDegenerate);
  EXPECT_EQ(FitPlaneRansac(line, {}, {}).error().code, ErrorCode::kDegenerate);
  PlaneRansacOptions bad;
  bad.threshold = 0.0;
  EXPECT_EQ(FitPlaneRansac(line, {}, bad).error().code, ErrorCode::kInvalidArgument);
  const std::vector<Vector3f> same(5, Vector3f::Ones());
  EXPECT_EQ(FitPlaneLeastSquares(same).error().code, ErrorCode::kDegenerate);
}

}  // namespace
}  // namespace asbuilt
