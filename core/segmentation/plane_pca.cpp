#include "core/segmentation/plane_pca.h"

#include <Eigen/Eigenvalues>

namespace asbuilt {

namespace {

struct Moments {
  double x = 0, y = 0, z = 0;                       // sums of p - center
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;  // sums of products
};

// One scalar chain a moment, nothing for the compiler to pack. The
// differences are taken in float, then widened, as ComputeLocalPca does.
Moments Accumulate(std::span<const Eigen::Vector3f> points, std::span<const uint32_t> indices,
                   const Eigen::Vector3f& center) {
  Moments m;
  const float cx = center.x(), cy = center.y(), cz = center.z();
  for (const uint32_t i : indices) {
    const float* p = points[i].data();
    const double dx = static_cast<double>(p[0] - cx);
    const double dy = static_cast<double>(p[1] - cy);
    const double dz = static_cast<double>(p[2] - cz);
    m.x += dx;
    m.y += dy;
    m.z += dz;
    m.xx += dx * dx;
    m.xy += dx * dy;
    m.xz += dx * dz;
    m.yy += dy * dy;
    m.yz += dy * dz;
    m.zz += dz * dz;
  }
  return m;
}

}  // namespace

LocalPca ComputePlanePca(std::span<const Eigen::Vector3f> points, std::span<const uint32_t> indices,
                         const Eigen::Vector3f& center) {
  LocalPca out;
  const size_t n = indices.size();
  if (n < 3) return out;
  const Moments m = Accumulate(points, indices, center);
  const double inv = 1.0 / static_cast<double>(n);
  const double mx = m.x * inv, my = m.y * inv, mz = m.z * inv;
  Eigen::Matrix3d cov;
  cov(0, 0) = m.xx * inv - mx * mx;
  cov(0, 1) = m.xy * inv - mx * my;
  cov(0, 2) = m.xz * inv - mx * mz;
  cov(1, 1) = m.yy * inv - my * my;
  cov(1, 2) = m.yz * inv - my * mz;
  cov(2, 2) = m.zz * inv - mz * mz;
  cov(1, 0) = cov(0, 1);
  cov(2, 0) = cov(0, 2);
  cov(2, 1) = cov(1, 2);
  const double trace = cov.trace();
  if (!(trace > 0.0)) return out;
  // Unit trace: computeDirect's closed form is accurate there.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(cov / trace);
  out.eigenvalues = solver.eigenvalues() * trace;
  out.normal = solver.eigenvectors().col(0).cast<float>().normalized();
  out.curvature = static_cast<float>(solver.eigenvalues()[0]);
  // Collinear (or coincident) neighbourhoods have no plane: lambda1 ~ 0.
  out.valid = out.normal.allFinite() && solver.eigenvalues()[1] > 1e-6;
  return out;
}

}  // namespace asbuilt
