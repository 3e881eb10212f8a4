#include "core/synth/cylinder_surface.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace asbuilt::synth {

Result<CylinderSurface> CylinderSurface::Create(const Eigen::Vector3d& base, const Eigen::Vector3d& axis,
                                                double radius, double length, CylinderCaps caps) {
  if (!base.allFinite() || !axis.allFinite() || axis.norm() < 1e-12) {
    return MakeError(ErrorCode::kInvalidArgument, "cylinder: base and axis must be finite, axis non-zero");
  }
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    return MakeError(ErrorCode::kInvalidArgument, "cylinder: radius must be finite and > 0");
  }
  if (!(length > 0.0) || !std::isfinite(length)) {
    return MakeError(ErrorCode::kInvalidArgument, "cylinder: length must be finite and > 0");
  }
  for (double inner : {caps.start_inner_radius, caps.end_inner_radius}) {
    if (!(inner >= 0.0 && inner < radius)) {
      return MakeError(ErrorCode::kInvalidArgument, "cylinder: cap inner radius must be in [0, radius)");
    }
  }
  CylinderSurface s;
  s.base_ = base;
  s.axis_ = axis.normalized();
  s.u_ = AnyPerpendicular(s.axis_);
  s.v_ = s.axis_.cross(s.u_);
  s.radius_ = radius;
  s.length_ = length;
  s.caps_ = caps;
  s.start_cap_ = {base, -s.axis_, caps.start_inner_radius, radius};
  s.end_cap_ = {base + length * s.axis_, s.axis_, caps.end_inner_radius, radius};
  return s;
}

double CylinderSurface::LateralArea() const { return 2.0 * std::numbers::pi * radius_ * length_; }

double CylinderSurface::Area() const {
  return LateralArea() + (caps_.start ? start_cap_.Area() : 0.0) + (caps_.end ? end_cap_.Area() : 0.0);
}

std::optional<SurfaceHit> CylinderSurface::Intersect(const Ray& ray) const {
  std::optional<SurfaceHit> best;
  double t_best = ray.t_max;
  const Eigen::Vector3d rel = ray.origin - base_;
  const double oh = rel.dot(axis_), dh = ray.direction.dot(axis_);
  const Eigen::Vector3d op = rel - oh * axis_;
  const Eigen::Vector3d dp = ray.direction - dh * axis_;
  const double a = dp.squaredNorm();
  if (a > 1e-300) {
    const double b = op.dot(dp);  // half of the linear coefficient
    const double c = op.squaredNorm() - radius_ * radius_;
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      // Stable roots: q = -(b + sign(b) sqrt(disc)); t = q/a and c/q.
      const double q = -(b + std::copysign(std::sqrt(disc), b));
      double roots[2] = {q / a, q != 0.0 ? c / q : q / a};
      if (roots[0] > roots[1]) std::swap(roots[0], roots[1]);
      for (double t : roots) {
        if (!(t > ray.t_min && t < t_best)) continue;
        const double h = oh + t * dh;
        if (h < 0.0 || h > length_) continue;
        t_best = t;
        best = SurfaceHit{t, ((op + t * dp) / radius_).normalized(), 0};
        break;
      }
    }
  }
  Ray clipped = ray;
  for (int cap = 0; cap < 2; ++cap) {
    if (!(cap == 0 ? caps_.start : caps_.end)) continue;
    const Annulus& ring = cap == 0 ? start_cap_ : end_cap_;
    clipped.t_max = t_best;
    if (auto t = ring.Intersect(clipped)) {
      t_best = *t;
      best = SurfaceHit{*t, ring.normal, 1 + cap};
    }
  }
  return best;
}

double CylinderSurface::Distance(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d rel = p - base_;
  const double h = rel.dot(axis_);
  const double radial = (rel - h * axis_).norm();
  const double along = h - std::clamp(h, 0.0, length_);  // 0 beside the lateral surface
  double best = std::hypot(radial - radius_, along);
  if (caps_.start) best = std::min(best, start_cap_.Distance(p));
  if (caps_.end) best = std::min(best, end_cap_.Distance(p));
  return best;
}

void CylinderSurface::SampleCount(Rng& rng, size_t count, std::vector<SurfaceSample>& out) const {
  const double lateral = LateralArea();
  const double start = caps_.start ? start_cap_.Area() : 0.0;
  const double total = Area();
  for (size_t k = 0; k < count; ++k) {
    const double pick = rng.Uniform() * total;
    if (pick < lateral) {
      const double phi = 2.0 * std::numbers::pi * rng.Uniform();
      const Eigen::Vector3d radial = std::cos(phi) * u_ + std::sin(phi) * v_;
      out.push_back({base_ + rng.Uniform() * length_ * axis_ + radius_ * radial, radial, 0});
    } else if (pick < lateral + start) {
      out.push_back({start_cap_.Sample(rng), start_cap_.normal, 1});
    } else {
      out.push_back({end_cap_.Sample(rng), end_cap_.normal, 2});
    }
  }
}

Eigen::AlignedBox3d CylinderSurface::Bounds() const {
  // A disk of radius r with unit normal a extends r * sqrt(1 - a_k^2) along axis k.
  const Eigen::Vector3d half = radius_ * (Eigen::Vector3d::Ones() - axis_.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  const Eigen::Vector3d end = base_ + length_ * axis_;
  Eigen::AlignedBox3d box(base_.cwiseMin(end) - half, base_.cwiseMax(end) + half);
  return box;
}

}  // namespace asbuilt::synth
