// Step 4 of the pick method: the section circle. The band is projected to
// the refined normal plane; an algebraic (Kasa) fit gives the start, and a
// geometric fit of sum rho((|p - c| - r)^2) with a Cauchy loss rho refines
// it: with Ceres (Levenberg-Marquardt), and, as the paper did, with plain
// gradient descent and an Armijo step (kept for comparison; same objective).
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "core/common/error.h"

namespace asbuilt {

struct Circle2 {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
};

struct CircleFit {
  Circle2 circle;
  double rms = 0.0;        // RMS of |p - c| - r over the inliers (|e| <= 3 x loss scale)
  size_t inliers = 0;
  int iterations = 0;      // optimizer iterations
  bool converged = false;
};

// An orthonormal frame of the normal plane: p -> ((p - origin).u, (p - origin).v).
struct SectionFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d u = Eigen::Vector3d::UnitX(), v = Eigen::Vector3d::UnitY();

  static SectionFrame Make(const Eigen::Vector3d& origin, const Eigen::Vector3d& axis);
  Eigen::Vector2d Project(const Eigen::Vector3d& p) const;
  Eigen::Vector3d Lift(const Eigen::Vector2d& q) const { return origin + q.x() * u + q.y() * v; }
};

std::vector<Eigen::Vector2d> ProjectToSection(std::span<const Eigen::Vector3f> points,
                                              std::span<const uint32_t> indices, const SectionFrame& frame);

// Kasa's fit: least squares on x^2 + y^2 + D x + E y + F = 0 (centred for
// conditioning). kDegenerate for < 3 points or collinear/coincident points,
// kInvalidArgument for non-finite ones.
Result<Circle2> FitCircleAlgebraic(std::span<const Eigen::Vector2d> points);

struct CircleRefineOptions {
  double loss_scale = 0.0;   // m, Cauchy scale (> 0)
  int max_iterations = 100;  // Ceres; gradient descent uses 200 x this
  double tolerance = 1e-12;  // relative step / gradient tolerance
};

// Ceres LM with CauchyLoss(loss_scale). kDegenerate if it fails or the
// circle leaves the finite range.
Result<CircleFit> RefineCircleCeres(std::span<const Eigen::Vector2d> points, const Circle2& start,
                                    const CircleRefineOptions& options);
// The paper's gradient descent with Armijo backtracking on the same objective.
Result<CircleFit> RefineCircleGradient(std::span<const Eigen::Vector2d> points, const Circle2& start,
                                       const CircleRefineOptions& options);

}  // namespace asbuilt
