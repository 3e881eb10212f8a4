#include "core/fitting/section_circle.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>

namespace asbuilt {
namespace {

struct CircleResidual {
  explicit CircleResidual(const Eigen::Vector2d& p) : p_(p) {}
  template <typename T>
  bool operator()(const T* c, T* e) const {
    const T dx = T(p_.x()) - c[0], dy = T(p_.y()) - c[1];
    e[0] = ceres::sqrt(dx * dx + dy * dy) - c[2];
    return true;
  }
  Eigen::Vector2d p_;
};

// sum a^2 log(1 + e^2 / a^2) and its gradient in (cx, cy, r).
double CauchyObjective(std::span<const Eigen::Vector2d> pts, const Eigen::Vector3d& x, double a,
                       Eigen::Vector3d* grad) {
  double f = 0.0;
  if (grad) grad->setZero();
  const double a2 = a * a;
  for (const auto& p : pts) {
    const Eigen::Vector2d d = p - x.head<2>();
    const double dist = d.norm();
    const double e = dist - x[2];
    f += a2 * std::log1p(e * e / a2);
    if (grad && dist > 0) {
      const double de = 2.0 * e / (1.0 + e * e / a2);
      grad->head<2>() -= de * d / dist;
      (*grad)[2] -= de;
    }
  }
  return f;
}

void Summarize(std::span<const Eigen::Vector2d> pts, double scale, CircleFit& fit) {
  double sse = 0.0;
  fit.inliers = 0;
  for (const auto& p : pts) {
    const double e = (p - fit.circle.centre).norm() - fit.circle.radius;
    if (std::abs(e) > 3.0 * scale) continue;
    sse += e * e;
    ++fit.inliers;
  }
  fit.rms = fit.inliers ? std::sqrt(sse / static_cast<double>(fit.inliers)) : 0.0;
}

Status ValidateRefine(std::span<const Eigen::Vector2d> pts, const Circle2& start, const CircleRefineOptions& o) {
  if (pts.size() < 3) return MakeError(ErrorCode::kDegenerate, "circle fit: fewer than 3 points");
  if (!start.centre.allFinite() || !(start.radius > 0) || !std::isfinite(start.radius))
    return MakeError(ErrorCode::kInvalidArgument, "circle fit: start circle not finite with radius > 0");
  if (!(o.loss_scale > 0) || !std::isfinite(o.loss_scale)) return MakeError(ErrorCode::kInvalidArgument, "loss_scale: must be > 0");
  if (o.max_iterations < 1 || !(o.tolerance > 0)) return MakeError(ErrorCode::kInvalidArgument, "max_iterations >= 1 and tolerance > 0 needed");
  return Status::Ok();
}

}  // namespace

SectionFrame SectionFrame::Make(const Eigen::Vector3d& origin, const Eigen::Vector3d& axis) {
  SectionFrame f;
  f.origin = origin;
  f.axis = axis.normalized();
  f.u = f.axis.unitOrthogonal();
  f.v = f.axis.cross(f.u);
  return f;
}

Eigen::Vector2d SectionFrame::Project(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - origin;
  return {d.dot(u), d.dot(v)};
}

std::vector<Eigen::Vector2d> ProjectToSection(std::span<const Eigen::Vector3f> points,
                                              std::span<const uint32_t> indices, const SectionFrame& frame) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(indices.size());
  for (const uint32_t i : indices) out.push_back(frame.Project(points[i].cast<double>()));
  return out;
}

Result<Circle2> FitCircleAlgebraic(std::span<const Eigen::Vector2d> pts) {
  if (pts.size() < 3) return MakeError(ErrorCode::kDegenerate, "circle fit: fewer than 3 points");
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : pts) {
    if (!p.allFinite()) return MakeError(ErrorCode::kInvalidArgument, "circle fit: non-finite point");
    mean += p;
  }
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  const Eigen::Vector2d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvalues();
  // A line (or one point) has no circle: the spread across it is ~0.
  if (!(ev[1] > 0) || ev[0] <= 1e-12 * ev[1])
    return MakeError(ErrorCode::kDegenerate, "circle fit: points are collinear or coincident");
  const double s = std::sqrt(ev[1] / static_cast<double>(pts.size()));
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (const auto& p : pts) {
    const Eigen::Vector2d q = (p - mean) / s;
    const Eigen::Vector3d row(q.x(), q.y(), 1.0);
    ata += row * row.transpose();
    atb -= row * q.squaredNorm();
  }
  const Eigen::Vector3d c = ata.ldlt().solve(atb);
  const Eigen::Vector2d centre(-0.5 * c[0], -0.5 * c[1]);
  const double r2 = centre.squaredNorm() - c[2];
  if (!(r2 > 0) || !c.allFinite()) return MakeError(ErrorCode::kDegenerate, "circle fit: no real circle through the points");
  return Circle2{mean + s * centre, s * std::sqrt(r2)};
}

Result<CircleFit> RefineCircleCeres(std::span<const Eigen::Vector2d> pts, const Circle2& start,
                                    const CircleRefineOptions& options) {
  if (Status s = ValidateRefine(pts, start, options); !s.ok()) return s.error();
  double x[3] = {start.centre.x(), start.centre.y(), start.radius};
  ceres::Problem problem;
  for (const auto& p : pts)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CircleResidual, 1, 3>(new CircleResidual(p)),
                             new ceres::CauchyLoss(options.loss_scale), x);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.tolerance * 1e-3;
  so.gradient_tolerance = options.tolerance * 1e-3;
  so.parameter_tolerance = options.tolerance;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  CircleFit fit;
  fit.circle = {Eigen::Vector2d(x[0], x[1]), std::abs(x[2])};
  if (!summary.IsSolutionUsable() || !fit.circle.centre.allFinite() || !std::isfinite(fit.circle.radius))
    return MakeError(ErrorCode::kDegenerate, "circle fit: Ceres failed: " + summary.message);
  fit.iterations = static_cast<int>(summary.iterations.size()) - 1;
  fit.converged = summary.termination_type == ceres::CONVERGENCE;
  Summarize(pts, options.loss_scale, fit);
  return fit;
}

Result<CircleFit> RefineCircleGradient(std::span<const Eigen::Vector2d> pts, const Circle2& start,
                                       const CircleRefineOptions& options) {
  if (Status s = ValidateRefine(pts, start, options); !s.ok()) return s.error();
  Eigen::Vector3d x(start.centre.x(), start.centre.y(), start.radius);
  Eigen::Vector3d g;
  double f = CauchyObjective(pts, x, options.loss_scale, &g);
  // Armijo: accept the largest step t = t0 / 2^k with f(x - t g) <= f - c t |g|^2.
  double t = 1.0 / static_cast<double>(pts.size());
  CircleFit fit;
  const int max_iterations = 200 * options.max_iterations;
  for (int it = 0; it < max_iterations; ++it) {
    const double g2 = g.squaredNorm();
    fit.iterations = it;
    if (!(g2 > 0)) { fit.converged = true; break; }
    t *= 2.0;  // let the step grow again after a run of short ones
    Eigen::Vector3d next;
    Eigen::Vector3d next_g;
    double next_f = 0;
    bool accepted = false;
    for (int k = 0; k < 60; ++k, t *= 0.5) {
      next = x - t * g;
      next_f = CauchyObjective(pts, next, options.loss_scale, &next_g);
      if (next_f <= f - 1e-4 * t * g2) { accepted = true; break; }
    }
    if (!accepted) { fit.converged = true; break; }  // no descent left at double precision
    const double step = (next - x).norm();
    x = next;
    f = next_f;
    g = next_g;
    if (step <= options.tolerance * std::max(1.0, std::abs(x[2]))) { fit.converged = true; break; }
  }
  fit.circle = {x.head<2>(), std::abs(x[2])};
  if (!fit.circle.centre.allFinite() || !std::isfinite(fit.circle.radius))
    return MakeError(ErrorCode::kDegenerate, "circle fit: gradient descent diverged");
  Summarize(pts, options.loss_scale, fit);
  return fit;
}

}  // namespace asbuilt
