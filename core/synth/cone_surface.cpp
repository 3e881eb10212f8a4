#include "core/synth/cone_surface.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace asbuilt::synth {

Result<ConeSurface> ConeSurface::Create(const Eigen::Vector3d& base, const Eigen::Vector3d& axis, double length,
                                        double radius_start, double radius_end, bool cap_start, bool cap_end) {
  if (!base.allFinite() || !axis.allFinite() || axis.norm() < 1e-12) {
    return MakeError(ErrorCode::kInvalidArgument, "cone: base and axis must be finite, axis non-zero");
  }
  if (!(length > 0.0) || !std::isfinite(length)) {
    return MakeError(ErrorCode::kInvalidArgument, "cone: length must be finite and > 0");
  }
  if (!(radius_start > 0.0 && radius_end > 0.0) || !std::isfinite(radius_start) || !std::isfinite(radius_end)) {
    return MakeError(ErrorCode::kInvalidArgument, "cone: radius_start and radius_end must be finite and > 0");
  }
  ConeSurface s;
  s.base_ = base;
  s.axis_ = axis.normalized();
  s.u_ = AnyPerpendicular(s.axis_);
  s.v_ = s.axis_.cross(s.u_);
  s.length_ = length;
  s.r0_ = radius_start;
  s.r1_ = radius_end;
  s.slope_ = (radius_end - radius_start) / length;
  s.cap_start_ = cap_start;
  s.cap_end_ = cap_end;
  s.start_cap_ = {base, -s.axis_, 0.0, radius_start};
  s.end_cap_ = {base + length * s.axis_, s.axis_, 0.0, radius_end};
  return s;
}

double ConeSurface::LateralArea() const {
  return std::numbers::pi * (r0_ + r1_) * std::hypot(length_, r1_ - r0_);
}

double ConeSurface::Area() const {
  return LateralArea() + (cap_start_ ? start_cap_.Area() : 0.0) + (cap_end_ ? end_cap_.Area() : 0.0);
}

Eigen::Vector3d ConeSurface::LateralNormal(const Eigen::Vector3d& radial_unit) const {
  // The generator rises by slope per unit of axis; the normal tilts against it.
  return (radial_unit - slope_ * axis_).normalized();
}

std::optional<SurfaceHit> ConeSurface::Intersect(const Ray& ray) const {
  std::optional<SurfaceHit> best;
  double t_best = ray.t_max;
  const Eigen::Vector3d rel = ray.origin - base_;
  const double oh = rel.dot(axis_), dh = ray.direction.dot(axis_);
  const Eigen::Vector3d op = rel - oh * axis_;
  const Eigen::Vector3d dp = ray.direction - dh * axis_;
  // |op + t dp|^2 = (r0 + k (oh + t dh))^2
  const double rad0 = RadiusAt(oh);
  const double a = dp.squaredNorm() - slope_ * slope_ * dh * dh;
  const double b = op.dot(dp) - slope_ * dh * rad0;  // half
  const double c = op.squaredNorm() - rad0 * rad0;
  double roots[2];
  int count = 0;
  if (std::abs(a) > 1e-14) {
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      const double q = -(b + std::copysign(std::sqrt(disc), b));
      roots[0] = q / a;
      roots[1] = q != 0.0 ? c / q : q / a;
      if (roots[0] > roots[1]) std::swap(roots[0], roots[1]);
      count = 2;
    }
  } else if (b != 0.0) {  // ray parallel to a generator: one root
    roots[0] = -c / (2.0 * b);
    count = 1;
  }
  for (int i = 0; i < count; ++i) {
    const double t = roots[i];
    if (!(t > ray.t_min && t < t_best)) continue;
    const double h = oh + t * dh;
    if (h < 0.0 || h > length_) continue;  // also rejects the mirrored nappe
    const Eigen::Vector3d radial = op + t * dp;
    if (radial.norm() < 1e-300) continue;
    t_best = t;
    best = SurfaceHit{t, LateralNormal(radial.normalized()), 0};
    break;
  }
  Ray clipped = ray;
  for (int cap = 0; cap < 2; ++cap) {
    if (!(cap == 0 ? cap_start_ : cap_end_)) continue;
    const Annulus& disk = cap == 0 ? start_cap_ : end_cap_;
    clipped.t_max = t_best;
    if (auto t = disk.Intersect(clipped)) {
      t_best = *t;
      best = SurfaceHit{*t, disk.normal, 1 + cap};
    }
  }
  return best;
}

double ConeSurface::Distance(const Eigen::Vector3d& p) const {
  // In the meridian half-plane of p, the lateral surface is the segment from
  // (r0, 0) to (r1, L); the nearest point of the surface lies in that plane.
  const Eigen::Vector3d rel = p - base_;
  const double h = rel.dot(axis_);
  const double radial = (rel - h * axis_).norm();
  const Eigen::Vector2d q(radial, h), a(r0_, 0.0), b(r1_, length_);
  const Eigen::Vector2d ab = b - a;
  const double s = std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  double best = (a + s * ab - q).norm();
  if (cap_start_) best = std::min(best, start_cap_.Distance(p));
  if (cap_end_) best = std::min(best, end_cap_.Distance(p));
  return best;
}

void ConeSurface::SampleCount(Rng& rng, size_t count, std::vector<SurfaceSample>& out) const {
  const double lateral = LateralArea();
  const double start = cap_start_ ? start_cap_.Area() : 0.0;
  const double total = Area();
  for (size_t k = 0; k < count; ++k) {
    const double pick = rng.Uniform() * total;
    if (pick < lateral) {
      // Area density along the axis is proportional to the radius: invert
      // the CDF r0 s + (r1 - r0) s^2 / 2 = U (r0 + r1) / 2.
      const double u = rng.Uniform();
      const double dr = r1_ - r0_;
      double s = u;
      if (std::abs(dr) > 1e-12 * r0_) {
        s = (-r0_ + std::sqrt(r0_ * r0_ + dr * u * (r0_ + r1_))) / dr;
      }
      const double h = s * length_;
      const double phi = 2.0 * std::numbers::pi * rng.Uniform();
      const Eigen::Vector3d radial = std::cos(phi) * u_ + std::sin(phi) * v_;
      out.push_back({base_ + h * axis_ + RadiusAt(h) * radial, LateralNormal(radial), 0});
    } else if (pick < lateral + start) {
      out.push_back({start_cap_.Sample(rng), start_cap_.normal, 1});
    } else {
      out.push_back({end_cap_.Sample(rng), end_cap_.normal, 2});
    }
  }
}

Eigen::AlignedBox3d ConeSurface::Bounds() const {
  const Eigen::Vector3d spread = (Eigen::Vector3d::Ones() - axis_.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  const Eigen::Vector3d end = base_ + length_ * axis_;
  Eigen::AlignedBox3d box(base_ - r0_ * spread, base_ + r0_ * spread);
  box.extend(Eigen::AlignedBox3d(end - r1_ * spread, end + r1_ * spread));
  return box;
}

}  // namespace asbuilt::synth
