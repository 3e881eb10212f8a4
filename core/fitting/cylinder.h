// The cylinder every fitting step shares. Coordinates are the LOCAL (float
// offset) coordinates of the PointCloud the cylinder was fitted to; callers
// carry the cloud's double origin separately, so georeferenced output
// (x = 500000) keeps its millimetres when converted back.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace asbuilt {

struct Cylinder {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();      // a point on the axis
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // unit axis direction
  double radius = 0.0;                                   // m
};

// A finite piece of a cylinder: axis parameters t in [start, end] measured
// along cylinder.direction from cylinder.point.
struct PipeSegment {
  Cylinder cylinder;
  double start = 0.0;
  double end = 0.0;
};

// Axis parameter of p's projection onto the axis.
inline double AxisParameter(const Cylinder& c, const Eigen::Vector3d& p) {
  return (p - c.point).dot(c.direction);
}

// The point of the axis at parameter t.
inline Eigen::Vector3d AxisPoint(const Cylinder& c, double t) {
  return c.point + t * c.direction;
}

// Distance of p from the axis line.
inline double DistanceToAxis(const Cylinder& c, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - c.point;
  return (d - d.dot(c.direction) * c.direction).norm();
}

// Signed distance of p from the (infinite) cylinder surface: > 0 outside.
inline double SignedSurfaceDistance(const Cylinder& c, const Eigen::Vector3d& p) {
  return DistanceToAxis(c, p) - c.radius;
}

// Angle between two axis directions in degrees, ignoring their sign
// (a pipe's axis has no orientation): in [0, 90].
inline double AxisAngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double na = a.norm(), nb = b.norm();
  if (!(na > 0.0) || !(nb > 0.0)) return 90.0;
  const double cross = a.cross(b).norm() / (na * nb);
  const double dot = std::abs(a.dot(b)) / (na * nb);
  // atan2 keeps precision for small angles, where acos(dot) loses it.
  return std::atan2(cross, dot) * 180.0 / 3.14159265358979323846;
}

}  // namespace asbuilt
