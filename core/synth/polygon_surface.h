// A planar polygon (floor, a wall face, one face of a prism). Non-convex
// polygons are fine as long as they are simple. The normal follows the
// vertex order by the right-hand rule; the surface is two-sided for ray
// casting but reports that one normal (part 0).
#pragma once

#include <vector>

#include "core/common/error.h"
#include "core/synth/polygon2d.h"
#include "core/synth/surface.h"

namespace asbuilt::synth {

class PolygonSurface final : public Surface {
 public:
  // Vertices must be coplanar (within 1e-9 m plus 1e-9 of the size) and
  // form a simple polygon.
  static Result<PolygonSurface> Create(std::vector<Eigen::Vector3d> vertices);

  std::optional<SurfaceHit> Intersect(const Ray& ray) const override;
  double Distance(const Eigen::Vector3d& p) const override;
  double Area() const override { return area_; }
  void SampleCount(Rng& rng, size_t count, std::vector<SurfaceSample>& out) const override;
  Eigen::AlignedBox3d Bounds() const override;
  std::string_view Kind() const override { return "polygon"; }

  const std::vector<Eigen::Vector3d>& vertices() const { return vertices_; }
  // Plane: normal() . x + offset() = 0.
  const Eigen::Vector3d& normal() const { return normal_; }
  double offset() const { return offset_; }
  // Local 2D coordinates of a point of the plane (axes u, v of the plane).
  Eigen::Vector2d ToPlane(const Eigen::Vector3d& p) const;
  const Ring2d& ring() const { return ring_; }

 private:
  PolygonSurface() = default;

  std::vector<Eigen::Vector3d> vertices_;
  Eigen::Vector3d normal_, u_, v_, origin_;
  double offset_ = 0.0;
  double area_ = 0.0;
  Ring2d ring_;                                // CCW in (u, v)
  std::vector<std::array<int, 3>> triangles_;  // of ring_
  std::vector<double> cumulative_area_;        // per triangle, for sampling
};

}  // namespace asbuilt::synth
