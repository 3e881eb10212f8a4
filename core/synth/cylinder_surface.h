// A finite circular cylinder with optional flat caps: pipes (open ends),
// flanges (caps as rings around the pipe), rebar stubs (capped).
//
// The axis runs from `base` along `axis` for `length`. Parts: 0 = lateral
// surface, 1 = start cap (normal -axis), 2 = end cap (+axis). A cap is a
// ring between its inner radius and the cylinder's radius.
#pragma once

#include "core/common/error.h"
#include "core/synth/annulus.h"
#include "core/synth/surface.h"

namespace asbuilt::synth {

struct CylinderCaps {
  bool start = false;
  bool end = false;
  double start_inner_radius = 0.0;  // 0: a full disk
  double end_inner_radius = 0.0;
};

class CylinderSurface final : public Surface {
 public:
  static Result<CylinderSurface> Create(const Eigen::Vector3d& base, const Eigen::Vector3d& axis,
                                        double radius, double length, CylinderCaps caps = {});

  std::optional<SurfaceHit> Intersect(const Ray& ray) const override;
  double Distance(const Eigen::Vector3d& p) const override;
  double Area() const override;
  void SampleCount(Rng& rng, size_t count, std::vector<SurfaceSample>& out) const override;
  Eigen::AlignedBox3d Bounds() const override;
  std::string_view Kind() const override { return "cylinder"; }

  const Eigen::Vector3d& base() const { return base_; }
  const Eigen::Vector3d& axis() const { return axis_; }
  double radius() const { return radius_; }
  double length() const { return length_; }
  const CylinderCaps& caps() const { return caps_; }

 private:
  CylinderSurface() = default;
  double LateralArea() const;

  Eigen::Vector3d base_, axis_, u_, v_;
  double radius_ = 0.0, length_ = 0.0;
  CylinderCaps caps_;
  Annulus start_cap_, end_cap_;
};

}  // namespace asbuilt::synth
