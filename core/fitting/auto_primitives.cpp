#include "core/fitting/auto_primitives.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace asbuilt {

std::optional<Cylinder> CylinderFromOrientedPoints(const Eigen::Vector3d& p1, const Eigen::Vector3d& n1,
                                                   const Eigen::Vector3d& p2, const Eigen::Vector3d& n2,
                                                   double min_normal_angle_deg, double max_radius_mismatch_m) {
  const double l1 = n1.norm(), l2 = n2.norm();
  if (!(l1 > 0.0) || !(l2 > 0.0) || !p1.allFinite() || !p2.allFinite()) return std::nullopt;
  const Eigen::Vector3d a = n1 / l1, b = n2 / l2;
  const Eigen::Vector3d cross = a.cross(b);
  const double sin_angle = cross.norm();
  if (!(sin_angle > std::sin(min_normal_angle_deg * std::numbers::pi / 180.0))) return std::nullopt;
  const Eigen::Vector3d axis = cross / sin_angle;
  // Both normal lines lie in planes perpendicular to the axis; their meeting
  // point in projection: p1 + s a = p2 + u b (least squares, a, b unit).
  Eigen::Vector3d w = p2 - p1;
  w -= w.dot(axis) * axis;
  const double c = a.dot(b), det = 1.0 - c * c;
  const double s = (a.dot(w) - c * b.dot(w)) / det;
  const double u = (c * a.dot(w) - b.dot(w)) / det;
  Cylinder cyl;
  cyl.direction = axis;
  cyl.point = 0.5 * ((p1 + s * a) + (p2 + u * b));
  const double r1 = DistanceToAxis(cyl, p1), r2 = DistanceToAxis(cyl, p2);
  if (!(std::abs(r1 - r2) <= max_radius_mismatch_m)) return std::nullopt;
  cyl.radius = 0.5 * (r1 + r2);
  if (!cyl.point.allFinite() || !std::isfinite(cyl.radius)) return std::nullopt;
  return cyl;
}

std::optional<AutoPlane> PlaneFromPoints(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                                         const Eigen::Vector3d& p3) {
  const Eigen::Vector3d e1 = p2 - p1, e2 = p3 - p1;
  const Eigen::Vector3d n = e1.cross(e2);
  const double len = n.norm();
  // Collinear when the triangle's height is a tiny fraction of its sides.
  if (!(len > 1e-6 * e1.norm() * e2.norm()) || !(len > 0.0)) return std::nullopt;
  AutoPlane plane;
  plane.normal = n / len;
  plane.offset = -plane.normal.dot(p1);
  return plane;
}

double UnorientedAngleDeg(const Eigen::Vector3d& normal, const Eigen::Vector3d& reference) {
  const double ln = normal.norm(), lr = reference.norm();
  if (!(ln > 0.0) || !(lr > 0.0) || !std::isfinite(ln)) return 90.0;
  const double c = std::min(1.0, std::abs(normal.dot(reference)) / (ln * lr));
  return std::acos(c) * 180.0 / std::numbers::pi;
}

namespace {

uint64_t Mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

SampleRng::SampleRng(uint64_t seed, uint64_t stream) : state_(Mix(Mix(seed) ^ (stream * 0x9e3779b97f4a7c15ULL))) {}

uint64_t SampleRng::Next() {
  state_ += 0x9e3779b97f4a7c15ULL;
  return Mix(state_);
}

double SampleRng::Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

uint32_t SampleRng::Below(uint32_t n) {
  // Lemire's multiply-shift: unbiased enough for n << 2^32 and portable.
  return static_cast<uint32_t>(((Next() >> 32) * static_cast<uint64_t>(n)) >> 32);
}

Eigen::Vector3d SampleRng::InUnitBall() {
  for (;;) {
    const Eigen::Vector3d v(2.0 * Uniform() - 1.0, 2.0 * Uniform() - 1.0, 2.0 * Uniform() - 1.0);
    if (v.squaredNorm() <= 1.0) return v;
  }
}

}  // namespace asbuilt
