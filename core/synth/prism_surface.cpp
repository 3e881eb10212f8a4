#include "core/synth/prism_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace asbuilt::synth {

Result<PrismSurface> PrismSurface::Create(Ring2d section, const Eigen::Vector3d& base,
                                          const Eigen::Vector3d& axis,
                                          const Eigen::Vector3d& u_axis, double length) {
  if (!(length > 0.0) || !std::isfinite(length)) {
    return MakeError(ErrorCode::kInvalidArgument, "prism: length must be finite and > 0");
  }
  if (!base.allFinite() || !axis.allFinite() || !u_axis.allFinite() || axis.norm() < 1e-12) {
    return MakeError(ErrorCode::kInvalidArgument, "prism: base and axis must be finite, axis non-zero");
  }
  if (const std::string problem = RingProblem(section); !problem.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "prism section: " + problem);
  }
  if (SignedArea(section) < 0.0) std::reverse(section.begin(), section.end());
  PrismSurface s;
  s.w_ = axis.normalized();
  const Eigen::Vector3d u = u_axis - u_axis.dot(s.w_) * s.w_;
  if (u.norm() < 1e-9) return MakeError(ErrorCode::kInvalidArgument, "prism: u_axis is parallel to axis");
  s.u_ = u.normalized();
  s.v_ = s.w_.cross(s.u_);
  s.base_ = base;
  s.length_ = length;
  s.section_ = std::move(section);

  const size_t n = s.section_.size();
  std::vector<Eigen::Vector3d> start, end;
  for (size_t i = 0; i < n; ++i) {
    start.push_back(s.SectionPoint(n - 1 - i, 0.0));  // reversed: normal -axis
    end.push_back(s.SectionPoint(i, length));
  }
  std::vector<std::vector<Eigen::Vector3d>> rings = {start, end};
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    rings.push_back({s.SectionPoint(i, 0.0), s.SectionPoint(j, 0.0), s.SectionPoint(j, length),
                     s.SectionPoint(i, length)});
  }
  for (auto& ring : rings) {
    auto face = PolygonSurface::Create(std::move(ring));
    if (!face.ok()) return MakeError(ErrorCode::kInvalidArgument, "prism face: " + face.error().message);
    s.area_ += face->Area();
    s.bounds_.extend(face->Bounds());
    s.faces_.push_back(std::move(face).value());
  }
  for (size_t i = 0; i < n; ++i) s.side_normals_.push_back(s.faces_[2 + i].normal());
  return s;
}

Eigen::Vector3d PrismSurface::SectionPoint(size_t i, double along) const {
  return base_ + section_[i].x() * u_ + section_[i].y() * v_ + along * w_;
}

std::optional<SurfaceHit> PrismSurface::Intersect(const Ray& ray) const {
  // In the prism frame the problem is 2D for the sides and 1D for the caps.
  const Eigen::Vector3d rel = ray.origin - base_;
  const Eigen::Vector2d o(rel.dot(u_), rel.dot(v_));
  const Eigen::Vector2d d(ray.direction.dot(u_), ray.direction.dot(v_));
  const double oz = rel.dot(w_), dz = ray.direction.dot(w_);
  std::optional<SurfaceHit> best;
  double t_best = ray.t_max;
  if (dz != 0.0) {
    for (int cap = 0; cap < 2; ++cap) {
      const double t = ((cap == 0 ? 0.0 : length_) - oz) / dz;
      if (t > ray.t_min && t < t_best && RingContains(section_, o + t * d)) {
        t_best = t;
        best = SurfaceHit{t, cap == 0 ? Eigen::Vector3d(-w_) : w_, cap};
      }
    }
  }
  const size_t n = section_.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = section_[i];
    const Eigen::Vector2d e = section_[(i + 1) % n] - a;
    // o + t d = a + s e  ->  solve with 2D cross products.
    const double denom = d.x() * e.y() - d.y() * e.x();
    if (denom == 0.0) continue;
    const Eigen::Vector2d ao = a - o;
    const double t = (ao.x() * e.y() - ao.y() * e.x()) / denom;
    if (!(t > ray.t_min && t < t_best)) continue;
    const double s = (ao.x() * d.y() - ao.y() * d.x()) / denom;
    if (s < 0.0 || s > 1.0) continue;
    const double z = oz + t * dz;
    if (z < 0.0 || z > length_) continue;
    t_best = t;
    best = SurfaceHit{t, side_normals_[i], static_cast<int>(2 + i)};
  }
  return best;
}

double PrismSurface::Distance(const Eigen::Vector3d& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& f : faces_) best = std::min(best, f.Distance(p));
  return best;
}

void PrismSurface::SampleCount(Rng& rng, size_t count, std::vector<SurfaceSample>& out) const {
  std::vector<double> cumulative;
  double sum = 0.0;
  for (const auto& f : faces_) cumulative.push_back(sum += f.Area());
  std::vector<SurfaceSample> one;
  for (size_t k = 0; k < count; ++k) {
    const double pick = rng.Uniform() * sum;
    const size_t part = std::min<size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(), faces_.size() - 1);
    one.clear();
    faces_[part].SampleCount(rng, 1, one);
    one[0].part = static_cast<int>(part);
    out.push_back(one[0]);
  }
}

}  // namespace asbuilt::synth
