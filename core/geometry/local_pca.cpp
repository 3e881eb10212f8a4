#include "core/geometry/local_pca.h"

#include <Eigen/Eigenvalues>

namespace asbuilt {

LocalPca ComputeLocalPca(std::span<const Eigen::Vector3f> points,
                         std::span<const uint32_t> indices, const Eigen::Vector3f& center) {
  LocalPca out;
  const size_t n = indices.size();
  if (n < 3) return out;
  // Shifted sums: mean and covariance of (p - center), numerically stable
  // because the shift is close to the points.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  for (const uint32_t i : indices) {
    const Eigen::Vector3d d = (points[i] - center).cast<double>();
    sum += d;
    xx += d.x() * d.x();
    xy += d.x() * d.y();
    xz += d.x() * d.z();
    yy += d.y() * d.y();
    yz += d.y() * d.z();
    zz += d.z() * d.z();
  }
  const double inv = 1.0 / static_cast<double>(n);
  const Eigen::Vector3d mean = sum * inv;
  Eigen::Matrix3d cov;
  cov(0, 0) = xx * inv - mean.x() * mean.x();
  cov(0, 1) = xy * inv - mean.x() * mean.y();
  cov(0, 2) = xz * inv - mean.x() * mean.z();
  cov(1, 1) = yy * inv - mean.y() * mean.y();
  cov(1, 2) = yz * inv - mean.y() * mean.z();
  cov(2, 2) = zz * inv - mean.z() * mean.z();
  cov(1, 0) = cov(0, 1);
  cov(2, 0) = cov(0, 2);
  cov(2, 1) = cov(1, 2);
  const double trace = cov.trace();
  if (!(trace > 0.0)) return out;
  // Scale to unit trace: computeDirect's closed form is accurate there.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(cov / trace);
  out.eigenvalues = solver.eigenvalues() * trace;
  out.normal = solver.eigenvectors().col(0).cast<float>().normalized();
  out.curvature = static_cast<float>(solver.eigenvalues()[0]);  // already / trace
  // Collinear (or single-point) neighbourhoods have no plane: lambda1 ~ 0.
  out.valid = out.normal.allFinite() && solver.eigenvalues()[1] > 1e-6;
  return out;
}

}  // namespace asbuilt
