#include "core/geometry/local_pca.h"

#include <Eigen/Eigenvalues>

namespace asbuilt {

LocalPca ComputeLocalPca(std::span<const Eigen::Vector3f> points,
                         std::span<const uint32_t> indices, const Eigen::Vector3f& center) {
  LocalPca out;
  const size_t n = indices.size();
  if (n < 3) return out;
  // Shifted sums: mean and covariance of (p - center), numerically stable
  // because the shift is close to the points. One scalar chain a moment:
  // with an Eigen vector sum GCC 12 -O3 packed the x and y sums through the
  // stack, a store-forwarding stall each neighbour that made the PCA cost
  // as much as the neighbour search (0.36 s -> 0.17 s for 730k points, k 50).
  const float cx = center.x(), cy = center.y(), cz = center.z();
  double sx = 0, sy = 0, sz = 0, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  for (const uint32_t i : indices) {
    const float* p = points[i].data();
    const double dx = static_cast<double>(p[0] - cx);
    const double dy = static_cast<double>(p[1] - cy);
    const double dz = static_cast<double>(p[2] - cz);
    sx += dx;
    sy += dy;
    sz += dz;
    xx += dx * dx;
    xy += dx * dy;
    xz += dx * dz;
    yy += dy * dy;
    yz += dy * dz;
    zz += dz * dz;
  }
  const double inv = 1.0 / static_cast<double>(n);
  const double mx = sx * inv, my = sy * inv, mz = sz * inv;
  Eigen::Matrix3d cov;
  cov(0, 0) = xx * inv - mx * mx;
  cov(0, 1) = xy * inv - mx * my;
  cov(0, 2) = xz * inv - mx * mz;
  cov(1, 1) = yy * inv - my * my;
  cov(1, 2) = yz * inv - my * mz;
  cov(2, 2) = zz * inv - mz * mz;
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
