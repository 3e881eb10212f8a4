#include "core/fitting/local_surface.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/geometry/local_pca.h"

namespace asbuilt {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Variance of e^T H e (H the Hessian [[2a, b], [b, 2c]]) for a unit tangent
// e = (cos t, sin t), from the covariance of (a, b, c).
double CurvatureVariance(const Eigen::Matrix3d& cov_abc, const Eigen::Vector2d& e) {
  const Eigen::Vector3d g(2 * e.x() * e.x(), 2 * e.x() * e.y(), 2 * e.y() * e.y());
  return std::max(0.0, g.dot(cov_abc * g));
}

// Principal curvatures and directions of the height field at (0, 0).
void PrincipalCurvatures(const Vector6d& c, const Eigen::Matrix3d& frame, const Eigen::Matrix3d& cov_abc,
                         CurvatureFit& fit) {
  const double du = c[3], dv = c[4];
  const double w = std::sqrt(1.0 + du * du + dv * dv);
  Eigen::Matrix2d first;
  first << 1 + du * du, du * dv, du * dv, 1 + dv * dv;
  Eigen::Matrix2d second;
  second << 2 * c[0], c[1], c[1], 2 * c[2];
  second /= w;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> solver(second, first);
  const Eigen::Vector2d k = solver.eigenvalues();
  const int big = std::abs(k[1]) >= std::abs(k[0]) ? 1 : 0;
  const Eigen::Vector3d xu = frame.col(0) + du * frame.col(2);
  const Eigen::Vector3d xv = frame.col(1) + dv * frame.col(2);
  auto direction = [&](int i) {
    const Eigen::Vector2d x = solver.eigenvectors().col(i);
    return Eigen::Vector3d(x[0] * xu + x[1] * xv).normalized();
  };
  auto tangent = [&](int i) { return Eigen::Vector2d(solver.eigenvectors().col(i)).normalized(); };
  fit.k1 = k[big];
  fit.k2 = k[1 - big];
  fit.dir1 = direction(big);
  fit.dir2 = direction(1 - big);
  fit.sigma_k1 = std::sqrt(CurvatureVariance(cov_abc, tangent(big))) / w;
  fit.sigma_k2 = std::sqrt(CurvatureVariance(cov_abc, tangent(1 - big))) / w;
  fit.normal = (frame.col(2) - du * frame.col(0) - dv * frame.col(1)).normalized();
}

}  // namespace

CurvatureFit FitCurvatureAt(const KdTree& tree, const Eigen::Vector3d& pick, double radius, double noise,
                            int max_points, int min_points) {
  CurvatureFit fit;
  fit.radius = radius;
  std::vector<uint32_t> idx;
  std::vector<float> d2;
  const Eigen::Vector3f query = pick.cast<float>();
  tree.RadiusKnn(query, static_cast<float>(radius), max_points, idx, d2);
  fit.points = idx.size();
  if (idx.size() < static_cast<size_t>(std::max(min_points, 10))) return fit;
  if (idx.size() == static_cast<size_t>(max_points)) fit.radius = std::sqrt(static_cast<double>(d2.back()));
  const auto points = tree.points();
  const LocalPca pca = ComputeLocalPca(points, idx, query);
  if (!pca.valid) return fit;

  Eigen::Matrix3d frame;
  const Eigen::Vector3d n = pca.normal.cast<double>().normalized();
  frame.col(0) = n.unitOrthogonal();
  frame.col(1) = n.cross(frame.col(0));
  frame.col(2) = n;
  // Scaled by the radius so the normal equations stay well conditioned.
  const double s = fit.radius, inv = 1.0 / s;
  Matrix6d ata = Matrix6d::Zero();
  Vector6d atb = Vector6d::Zero();
  for (const uint32_t i : idx) {
    const Eigen::Vector3d q = frame.transpose() * ((points[i].cast<double>() - pick) * inv);
    const Vector6d row(q.x() * q.x(), q.x() * q.y(), q.y() * q.y(), q.x(), q.y(), 1.0);
    ata.selfadjointView<Eigen::Lower>().rankUpdate(row);
    atb += row * q.z();
  }
  ata = ata.selfadjointView<Eigen::Lower>();
  const Eigen::LDLT<Matrix6d> ldlt(ata);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-10)) return fit;
  const Vector6d cs = ldlt.solve(atb);
  double sse = 0.0;
  for (const uint32_t i : idx) {
    const Eigen::Vector3d q = frame.transpose() * ((points[i].cast<double>() - pick) * inv);
    const Vector6d row(q.x() * q.x(), q.x() * q.y(), q.y() * q.y(), q.x(), q.y(), 1.0);
    sse += std::pow(q.z() - row.dot(cs), 2);
  }
  const double m = static_cast<double>(idx.size());
  fit.rms = std::sqrt(sse / (m - 6.0)) * s;
  // Metres: a = a_s / s, d = d_s, f = f_s s; Var(a) = sigma^2 / s^4 [(A^T A)^-1].
  Vector6d c;
  c << cs[0] * inv, cs[1] * inv, cs[2] * inv, cs[3], cs[4], cs[5] * s;
  const double sigma = std::max(noise, fit.rms);
  const Matrix6d inverse = ldlt.solve(Matrix6d::Identity());
  const Eigen::Matrix3d cov_abc = inverse.topLeftCorner<3, 3>() * (sigma * sigma * inv * inv * inv * inv);
  PrincipalCurvatures(c, frame, cov_abc, fit);
  fit.foot = pick + c[5] * frame.col(2);
  fit.valid = std::isfinite(fit.rms) && std::isfinite(fit.k1) && std::isfinite(fit.k2);
  return fit;
}

Result<LocalSurface> FitLocalSurface(const KdTree& tree, const Eigen::Vector3d& pick, const CloudScale& scale,
                                     const LocalSurfaceOptions& options) {
  if (!pick.allFinite()) return MakeError(ErrorCode::kInvalidArgument, "pick: not a finite point");
  if (!(scale.spacing > 0.0) || !std::isfinite(scale.spacing) || !(scale.noise >= 0.0) || !std::isfinite(scale.noise))
    return MakeError(ErrorCode::kInvalidArgument, "scale: spacing must be > 0 and noise >= 0, both finite");
  if (!(options.base_radius >= 0.0) || !std::isfinite(options.base_radius))
    return MakeError(ErrorCode::kInvalidArgument, "base_radius: must be >= 0 and finite");
  if (options.scales < 1 || options.scales > 20)
    return MakeError(ErrorCode::kInvalidArgument, "scales: must be in [1, 20]");
  if (!(options.max_radius > 0.0) || options.max_points < 10 || options.min_points < 10 ||
      options.min_points > options.max_points || !(options.fair_rms_factor >= 1.0))
    return MakeError(ErrorCode::kInvalidArgument,
                     "local surface options: need max_radius > 0, 10 <= min_points <= max_points, fair_rms_factor >= 1");
  LocalSurface surface;
  surface.noise = scale.noise;
  surface.spacing = scale.spacing;
  const double base = options.base_radius > 0.0 ? options.base_radius
                                                : std::max(4.0 * scale.spacing, 3.0 * scale.noise);
  // A noise floor keeps the curvature errors honest on noise-free data.
  const double noise = std::max(scale.noise, 0.05 * scale.spacing);
  const double fair_rms = options.fair_rms_factor * noise + 0.2 * scale.spacing;
  double radius = std::min(base, options.max_radius);
  // Thin pipes: when the base patch already wraps further than a parabola
  // follows, shrink it while it keeps enough points (an edge stays bent at
  // every radius, so this does not turn an edge into a pipe).
  for (int shrink = 0; shrink < 2 && options.base_radius == 0.0; ++shrink) {
    const CurvatureFit probe = FitCurvatureAt(tree, pick, radius, noise, options.max_points, options.min_points);
    if (!probe.valid || probe.radius * std::abs(probe.k1) <= options.shrink_bend ||
        probe.points < static_cast<size_t>(3 * options.min_points))
      break;
    radius /= 1.5;
  }
  // Sparse places (a pipe's underside seen at grazing incidence, a scan
  // line's gap): grow the base until it holds enough points, twice at most,
  // so that empty space stays "too few points".
  for (int grow = 0; grow < 2 && options.base_radius == 0.0; ++grow) {
    const CurvatureFit probe = FitCurvatureAt(tree, pick, radius, noise, options.max_points, options.min_points);
    if (probe.valid || probe.points >= static_cast<size_t>(options.min_points) || 1.5 * radius > options.max_radius) break;
    radius *= 1.5;
  }
  for (int i = 0; i < options.scales; ++i, radius *= 1.5) {
    if (radius > options.max_radius * (1 + 1e-9)) break;
    CurvatureFit fit = FitCurvatureAt(tree, pick, radius, noise, options.max_points, options.min_points);
    if (i == 0) surface.nearest_points = fit.points;
    const bool fair = fit.valid && fit.rms <= fair_rms;
    const bool capped = fit.points == static_cast<size_t>(options.max_points);
    // Beyond ~0.9 of the radius of curvature a parabola no longer follows a
    // circle (k1 biased ~ 20 %): keep the smaller scale if there is one.
    const bool too_wide = fit.radius * std::abs(fit.k1) > options.max_bend;
    surface.fits.push_back(fit);
    if (!fair) break;  // larger radii only add edges and neighbours
    if (too_wide && surface.chosen >= 0) break;
    surface.chosen = static_cast<int>(surface.fits.size()) - 1;
    if (capped || too_wide) break;  // a larger radius would return the same points
  }
  return surface;
}

}  // namespace asbuilt
