// A closed prism: a simple (possibly non-convex) polygon section extruded
// along an axis, with both caps. Beams with trapezoid or I sections, walls,
// supports, precast components with corbels and re-entrant corners.
//
// Frame: the section lives in (u, v) with v = axis x u, and is extruded from
// `base` along `axis` for `length`. Parts: 0 = start cap (normal -axis),
// 1 = end cap (+axis), 2 + i = side face from section vertex i to i + 1
// (in the section's counter-clockwise order). All normals point outward.
#pragma once

#include <vector>

#include "core/common/error.h"
#include "core/synth/polygon_surface.h"

namespace asbuilt::synth {

class PrismSurface final : public Surface {
 public:
  // The section is reordered counter-clockwise if needed (section() returns
  // the order used). `u_axis` is made orthogonal to `axis`.
  static Result<PrismSurface> Create(Ring2d section, const Eigen::Vector3d& base,
                                     const Eigen::Vector3d& axis, const Eigen::Vector3d& u_axis,
                                     double length);

  std::optional<SurfaceHit> Intersect(const Ray& ray) const override;
  double Distance(const Eigen::Vector3d& p) const override;
  double Area() const override { return area_; }
  void SampleCount(Rng& rng, size_t count, std::vector<SurfaceSample>& out) const override;
  Eigen::AlignedBox3d Bounds() const override { return bounds_; }
  std::string_view Kind() const override { return "prism"; }

  const Ring2d& section() const { return section_; }
  // faces()[part]: the planar faces in part order (see the header comment).
  const std::vector<PolygonSurface>& faces() const { return faces_; }
  const Eigen::Vector3d& axis() const { return w_; }
  const Eigen::Vector3d& u_axis() const { return u_; }
  const Eigen::Vector3d& v_axis() const { return v_; }
  const Eigen::Vector3d& base() const { return base_; }
  double length() const { return length_; }
  // Section vertex i at distance `along` from the start cap, in 3D.
  Eigen::Vector3d SectionPoint(size_t i, double along) const;

 private:
  PrismSurface() = default;

  Ring2d section_;
  Eigen::Vector3d base_, u_, v_, w_;
  double length_ = 0.0;
  double area_ = 0.0;
  std::vector<PolygonSurface> faces_;
  std::vector<Eigen::Vector3d> side_normals_;
  Eigen::AlignedBox3d bounds_;
};

}  // namespace asbuilt::synth
