#include "core/synth/annulus.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace asbuilt::synth {

double Annulus::Area() const {
  return std::numbers::pi * (outer_radius * outer_radius - inner_radius * inner_radius);
}

std::optional<double> Annulus::Intersect(const Ray& ray) const {
  const double denom = normal.dot(ray.direction);
  if (denom == 0.0) return std::nullopt;
  const double t = normal.dot(center - ray.origin) / denom;
  if (!(t > ray.t_min && t < ray.t_max)) return std::nullopt;
  const double r2 = (ray.At(t) - center).squaredNorm();
  if (r2 > outer_radius * outer_radius || r2 < inner_radius * inner_radius) return std::nullopt;
  return t;
}

double Annulus::Distance(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d rel = p - center;
  const double height = rel.dot(normal);
  const double radial = (rel - height * normal).norm();
  const double nearest = std::clamp(radial, inner_radius, outer_radius);
  return std::hypot(height, radial - nearest);
}

Eigen::Vector3d Annulus::Sample(Rng& rng) const {
  const Eigen::Vector3d u = AnyPerpendicular(normal);
  const Eigen::Vector3d v = normal.cross(u);
  // Area-uniform: r^2 is uniform between the radii squared.
  const double r2 = inner_radius * inner_radius +
                    rng.Uniform() * (outer_radius * outer_radius - inner_radius * inner_radius);
  const double phi = 2.0 * std::numbers::pi * rng.Uniform();
  const double r = std::sqrt(r2);
  return center + r * (std::cos(phi) * u + std::sin(phi) * v);
}

}  // namespace asbuilt::synth
