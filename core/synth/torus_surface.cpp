#include "core/synth/torus_surface.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/synth/polynomial_roots.h"

namespace asbuilt::synth {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

double AngleIn0To2Pi(double x, double y) {
  double a = std::atan2(y, x);
  return a < 0.0 ? a + kTwoPi : a;
}
}  // namespace

Result<TorusSurface> TorusSurface::Create(const Eigen::Vector3d& centre, const Eigen::Vector3d& start_direction,
                                          const Eigen::Vector3d& plane_normal, double bend_radius,
                                          double tube_radius, double sweep_rad) {
  if (!centre.allFinite() || !start_direction.allFinite() || !plane_normal.allFinite() ||
      plane_normal.norm() < 1e-12) {
    return MakeError(ErrorCode::kInvalidArgument, "torus: centre and directions must be finite");
  }
  if (!(tube_radius > 0.0) || !(bend_radius > tube_radius) || !std::isfinite(bend_radius)) {
    return MakeError(ErrorCode::kInvalidArgument, "torus: need 0 < tube_radius < bend_radius (finite)");
  }
  if (!(sweep_rad > 0.0 && sweep_rad <= kTwoPi)) {
    return MakeError(ErrorCode::kInvalidArgument, "torus: sweep must be in (0, 2 pi]");
  }
  TorusSurface s;
  s.centre_ = centre;
  s.z_ = plane_normal.normalized();
  const Eigen::Vector3d x = start_direction - start_direction.dot(s.z_) * s.z_;
  if (x.norm() < 1e-9) {
    return MakeError(ErrorCode::kInvalidArgument, "torus: start_direction is parallel to plane_normal");
  }
  s.x_ = x.normalized();
  s.y_ = s.z_.cross(s.x_);
  s.R_ = bend_radius;
  s.r_ = tube_radius;
  s.sweep_ = sweep_rad;
  // Box of the centre-line arc (end points and axis extremes inside the
  // sweep), grown by the tube radius.
  std::vector<double> angles = {0.0, sweep_rad};
  for (int k = 0; k < 3; ++k) {
    const double extreme = std::atan2(s.y_[k], s.x_[k]);
    for (double a : {extreme, extreme + std::numbers::pi, extreme + kTwoPi, extreme - std::numbers::pi}) {
      if (a >= 0.0 && a <= sweep_rad) angles.push_back(a);
    }
  }
  for (double a : angles) s.bounds_.extend(s.CentreLine(a));
  s.bounds_.min().array() -= tube_radius;
  s.bounds_.max().array() += tube_radius;
  return s;
}

Eigen::Vector3d TorusSurface::CentreLine(double a) const {
  return centre_ + R_ * (std::cos(a) * x_ + std::sin(a) * y_);
}

Eigen::Vector3d TorusSurface::Tangent(double a) const { return -std::sin(a) * x_ + std::cos(a) * y_; }

Eigen::Vector3d TorusSurface::ToLocal(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - centre_;
  return {d.dot(x_), d.dot(y_), d.dot(z_)};
}

bool TorusSurface::InSweep(double x, double y) const {
  return sweep_ >= kTwoPi || AngleIn0To2Pi(x, y) <= sweep_;
}

double TorusSurface::Area() const { return kTwoPi * r_ * R_ * sweep_; }

std::optional<SurfaceHit> TorusSurface::Intersect(const Ray& ray) const {
  const Eigen::Vector3d o0 = ToLocal(ray.origin);
  const Eigen::Vector3d d(ray.direction.dot(x_), ray.direction.dot(y_), ray.direction.dot(z_));
  // Chord of the bounding sphere |p| <= R + r.
  const double outer = R_ + r_;
  const double b0 = o0.dot(d);
  const double disc = b0 * b0 - (o0.squaredNorm() - outer * outer);
  if (disc < 0.0) return std::nullopt;
  const double root = std::sqrt(disc);
  const double lo = std::max(ray.t_min, -b0 - root);
  const double hi = std::min(ray.t_max, -b0 + root);
  if (!(lo < hi)) return std::nullopt;
  // Shift the origin to the chord start: s = t - lo.
  const Eigen::Vector3d o = o0 + lo * d;
  const double k = o.squaredNorm() + R_ * R_ - r_ * r_;
  const double b = o.dot(d);
  const double four_r2 = 4.0 * R_ * R_;
  const double dxy = d.x() * d.x() + d.y() * d.y();
  const double odxy = o.x() * d.x() + o.y() * d.y();
  const double oxy = o.x() * o.x() + o.y() * o.y();
  const double coefficients[5] = {k * k - four_r2 * oxy, 4.0 * b * k - 2.0 * four_r2 * odxy,
                                  4.0 * b * b + 2.0 * k - four_r2 * dxy, 4.0 * b, 1.0};
  for (double s : RealRootsInInterval(coefficients, 0.0, hi - lo)) {
    const double t = lo + s;
    if (!(t > ray.t_min && t < ray.t_max)) continue;
    const Eigen::Vector3d p = o + s * d;
    if (!InSweep(p.x(), p.y())) continue;
    const double rho = std::hypot(p.x(), p.y());
    const Eigen::Vector3d tube_centre(R_ * p.x() / rho, R_ * p.y() / rho, 0.0);
    const Eigen::Vector3d n = (p - tube_centre).normalized();
    return SurfaceHit{t, n.x() * x_ + n.y() * y_ + n.z() * z_, 0};
  }
  return std::nullopt;
}

double TorusSurface::DistanceToEndCircle(const Eigen::Vector3d& local, double a) const {
  // The end circle at angle a: centre R e(a), in the plane spanned by e(a)
  // and z, i.e. normal to the tangent t(a).
  const Eigen::Vector3d e(std::cos(a), std::sin(a), 0.0);
  const Eigen::Vector3d t(-std::sin(a), std::cos(a), 0.0);
  const Eigen::Vector3d rel = local - R_ * e;
  const double height = rel.dot(t);
  const double in_plane = (rel - height * t).norm();
  return std::hypot(height, in_plane - r_);
}

double TorusSurface::Distance(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = ToLocal(p);
  // Along the sweep the squared distance to a tube point is smallest in the
  // meridian of p; outside the sweep the nearest point is on an end circle.
  if (InSweep(q.x(), q.y())) {
    const double rho = std::hypot(q.x(), q.y());
    return std::abs(std::hypot(rho - R_, q.z()) - r_);
  }
  return std::min(DistanceToEndCircle(q, 0.0), DistanceToEndCircle(q, sweep_));
}

void TorusSurface::SampleCount(Rng& rng, size_t count, std::vector<SurfaceSample>& out) const {
  for (size_t k = 0; k < count; ++k) {
    const double a = sweep_ * rng.Uniform();
    // Area element r (R + r cos psi) dpsi da: rejection-sample psi.
    double psi = 0.0;
    do {
      psi = kTwoPi * rng.Uniform();
    } while (rng.Uniform() * (R_ + r_) > R_ + r_ * std::cos(psi));
    const Eigen::Vector3d e = std::cos(a) * x_ + std::sin(a) * y_;
    const Eigen::Vector3d n = std::cos(psi) * e + std::sin(psi) * z_;
    out.push_back({centre_ + R_ * e + r_ * n, n, 0});
  }
}

}  // namespace asbuilt::synth
