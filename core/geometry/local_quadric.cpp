#include "core/geometry/local_quadric.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

namespace asbuilt {

LocalQuadric FitLocalQuadric(std::span<const Eigen::Vector3f> points,
                             std::span<const uint32_t> indices, const Eigen::Vector3f& center,
                             const LocalPca& pca) {
  LocalQuadric q;
  if (!pca.valid || indices.size() < 10) return q;
  const Eigen::Vector3d n = pca.normal.cast<double>().normalized();
  Eigen::Vector3d u = n.unitOrthogonal();
  const Eigen::Vector3d v = n.cross(u);
  q.frame.col(0) = u;
  q.frame.col(1) = v;
  q.frame.col(2) = n;
  q.center = center.cast<double>();

  // Coordinates are scaled by the neighbourhood size so the normal
  // equations stay well conditioned at any scale.
  double scale = 0.0;
  for (const uint32_t i : indices) scale = std::max(scale, (points[i].cast<double>() - q.center).norm());
  if (!(scale > 0.0)) return q;
  const double inv = 1.0 / scale;

  Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> atb = Eigen::Matrix<double, 6, 1>::Zero();
  for (const uint32_t i : indices) {
    const Eigen::Vector3d d = (points[i].cast<double>() - q.center) * inv;
    const double x = d.dot(u), y = d.dot(v), h = d.dot(n);
    const Eigen::Matrix<double, 6, 1> row(x * x, x * y, y * y, x, y, 1.0);
    ata.selfadjointView<Eigen::Lower>().rankUpdate(row);
    atb += row * h;
  }
  ata = ata.selfadjointView<Eigen::Lower>();
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(ata);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return q;
  const Eigen::Matrix<double, 6, 1> c = ldlt.solve(atb);

  double sse = 0.0;
  for (const uint32_t i : indices) {
    const Eigen::Vector3d d = (points[i].cast<double>() - q.center) * inv;
    const double x = d.dot(u), y = d.dot(v), h = d.dot(n);
    const double r = h - (c[0] * x * x + c[1] * x * y + c[2] * y * y + c[3] * x + c[4] * y + c[5]);
    sse += r * r;
  }
  const double m = static_cast<double>(indices.size());
  q.rms = std::sqrt(sse / (m - 6.0)) * scale;
  // Back to metres: h = s*H(x/s, y/s) => a' = a/s, d' = d, f' = f*s.
  q.coefficients << c[0] * inv, c[1] * inv, c[2] * inv, c[3], c[4], c[5] * scale;
  q.valid = std::isfinite(q.rms);
  return q;
}

}  // namespace asbuilt
