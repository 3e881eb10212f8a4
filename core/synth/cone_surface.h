// A cone frustum: concentric reducers. The axis runs from `base` along
// `axis` for `length`; the radius goes linearly from radius_start to
// radius_end. Parts: 0 = lateral surface, 1 = start cap (normal -axis),
// 2 = end cap (+axis); caps are optional full disks.
#pragma once

#include "core/common/error.h"
#include "core/synth/annulus.h"
#include "core/synth/surface.h"

namespace asbuilt::synth {

class ConeSurface final : public Surface {
 public:
  static Result<ConeSurface> Create(const Eigen::Vector3d& base, const Eigen::Vector3d& axis, double length,
                                    double radius_start, double radius_end, bool cap_start = false,
                                    bool cap_end = false);

  std::optional<SurfaceHit> Intersect(const Ray& ray) const override;
  double Distance(const Eigen::Vector3d& p) const override;
  double Area() const override;
  void SampleCount(Rng& rng, size_t count, std::vector<SurfaceSample>& out) const override;
  Eigen::AlignedBox3d Bounds() const override;
  std::string_view Kind() const override { return "cone"; }

  const Eigen::Vector3d& base() const { return base_; }
  const Eigen::Vector3d& axis() const { return axis_; }
  double length() const { return length_; }
  double radius_start() const { return r0_; }
  double radius_end() const { return r1_; }

 private:
  ConeSurface() = default;
  double LateralArea() const;
  double RadiusAt(double h) const { return r0_ + slope_ * h; }
  Eigen::Vector3d LateralNormal(const Eigen::Vector3d& radial_unit) const;

  Eigen::Vector3d base_, axis_, u_, v_;
  double length_ = 0.0, r0_ = 0.0, r1_ = 0.0, slope_ = 0.0;
  bool cap_start_ = false, cap_end_ = false;
  Annulus start_cap_, end_cap_;
};

}  // namespace asbuilt::synth
