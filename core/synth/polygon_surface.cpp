#include "core/synth/polygon_surface.h"

#include <algorithm>
#include <cmath>

namespace asbuilt::synth {

Result<PolygonSurface> PolygonSurface::Create(std::vector<Eigen::Vector3d> vertices) {
  if (vertices.size() < 3) {
    return MakeError(ErrorCode::kInvalidArgument, "polygon: fewer than 3 vertices");
  }
  Eigen::Vector3d newell = Eigen::Vector3d::Zero();
  Eigen::AlignedBox3d box;
  for (size_t i = 0; i < vertices.size(); ++i) {
    if (!vertices[i].allFinite()) {
      return MakeError(ErrorCode::kInvalidArgument, "polygon: vertex " + std::to_string(i) + " is not finite");
    }
    newell += vertices[i].cross(vertices[(i + 1) % vertices.size()]);
    box.extend(vertices[i]);
  }
  if (newell.norm() <= 1e-15) return MakeError(ErrorCode::kInvalidArgument, "polygon: zero area");
  PolygonSurface s;
  s.normal_ = newell.normalized();
  s.origin_ = vertices[0];
  s.offset_ = -s.normal_.dot(s.origin_);
  const double tolerance = 1e-9 * (1.0 + box.diagonal().norm());
  for (size_t i = 0; i < vertices.size(); ++i) {
    if (std::abs(s.normal_.dot(vertices[i]) + s.offset_) > tolerance) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "polygon: vertex " + std::to_string(i) + " is not in the plane of the others");
    }
  }
  s.u_ = AnyPerpendicular(s.normal_);
  s.v_ = s.normal_.cross(s.u_);
  s.vertices_ = std::move(vertices);
  for (const auto& p : s.vertices_) s.ring_.push_back(s.ToPlane(p));
  // (u, v, normal) is right-handed and the normal follows the vertex order,
  // so the ring is counter-clockwise.
  if (const std::string problem = RingProblem(s.ring_); !problem.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "polygon: " + problem);
  }
  s.triangles_ = TriangulateRing(s.ring_);
  double sum = 0.0;
  for (const auto& t : s.triangles_) {
    const Eigen::Vector2d e1 = s.ring_[t[1]] - s.ring_[t[0]], e2 = s.ring_[t[2]] - s.ring_[t[0]];
    sum += 0.5 * std::abs(e1.x() * e2.y() - e1.y() * e2.x());
    s.cumulative_area_.push_back(sum);
  }
  s.area_ = sum;
  return s;
}

Eigen::Vector2d PolygonSurface::ToPlane(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - origin_;
  return {d.dot(u_), d.dot(v_)};
}

std::optional<SurfaceHit> PolygonSurface::Intersect(const Ray& ray) const {
  const double denom = normal_.dot(ray.direction);
  if (std::abs(denom) < 1e-15) return std::nullopt;
  const double t = -(normal_.dot(ray.origin) + offset_) / denom;
  if (!(t > ray.t_min && t < ray.t_max)) return std::nullopt;
  if (!RingContains(ring_, ToPlane(ray.At(t)))) return std::nullopt;
  return SurfaceHit{t, normal_, 0};
}

double PolygonSurface::Distance(const Eigen::Vector3d& p) const {
  const double height = normal_.dot(p) + offset_;
  const Eigen::Vector2d q = ToPlane(p);
  if (RingContains(ring_, q)) return std::abs(height);
  return std::hypot(height, DistanceToRingBoundary(ring_, q));
}

void PolygonSurface::SampleCount(Rng& rng, size_t count, std::vector<SurfaceSample>& out) const {
  for (size_t k = 0; k < count; ++k) {
    const double pick = rng.Uniform() * area_;
    const size_t i = std::min<size_t>(
        std::upper_bound(cumulative_area_.begin(), cumulative_area_.end(), pick) - cumulative_area_.begin(),
        triangles_.size() - 1);
    const auto& t = triangles_[i];
    // Uniform in a triangle: fold the unit square's upper half back.
    double a = rng.Uniform(), b = rng.Uniform();
    if (a + b > 1.0) { a = 1.0 - a; b = 1.0 - b; }
    const Eigen::Vector2d q = ring_[t[0]] + a * (ring_[t[1]] - ring_[t[0]]) + b * (ring_[t[2]] - ring_[t[0]]);
    out.push_back({origin_ + q.x() * u_ + q.y() * v_, normal_, 0});
  }
}

Eigen::AlignedBox3d PolygonSurface::Bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& p : vertices_) box.extend(p);
  return box;
}

}  // namespace asbuilt::synth
