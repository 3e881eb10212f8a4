// A torus section: the outer surface of a pipe bend (long-radius elbow).
//
// The bend centre-line is the arc centre + R (cos a start + sin a v), a in
// [0, sweep], with v = plane_normal x start; the tube has radius r < R. The
// elbow starts at centre + R start heading along v. Open ends (the pipes
// continue), one part (0). Ray intersection solves the quartic exactly
// (RealRootsInInterval) after moving the ray origin to the bounding sphere,
// which keeps the coefficients well-conditioned for far-away scanners.
#pragma once

#include "core/common/error.h"
#include "core/synth/surface.h"

namespace asbuilt::synth {

class TorusSurface final : public Surface {
 public:
  static Result<TorusSurface> Create(const Eigen::Vector3d& centre, const Eigen::Vector3d& start_direction,
                                     const Eigen::Vector3d& plane_normal, double bend_radius,
                                     double tube_radius, double sweep_rad);

  std::optional<SurfaceHit> Intersect(const Ray& ray) const override;
  double Distance(const Eigen::Vector3d& p) const override;
  double Area() const override;
  void SampleCount(Rng& rng, size_t count, std::vector<SurfaceSample>& out) const override;
  Eigen::AlignedBox3d Bounds() const override { return bounds_; }
  std::string_view Kind() const override { return "torus"; }

  const Eigen::Vector3d& centre() const { return centre_; }
  const Eigen::Vector3d& start_direction() const { return x_; }
  const Eigen::Vector3d& plane_normal() const { return z_; }
  double bend_radius() const { return R_; }
  double tube_radius() const { return r_; }
  double sweep() const { return sweep_; }
  // Centre-line point and tangent at bend angle a.
  Eigen::Vector3d CentreLine(double a) const;
  Eigen::Vector3d Tangent(double a) const;

 private:
  TorusSurface() = default;
  Eigen::Vector3d ToLocal(const Eigen::Vector3d& p) const;
  bool InSweep(double x, double y) const;
  double DistanceToEndCircle(const Eigen::Vector3d& local, double a) const;

  Eigen::Vector3d centre_, x_, y_, z_;
  double R_ = 0.0, r_ = 0.0, sweep_ = 0.0;
  Eigen::AlignedBox3d bounds_;
};

}  // namespace asbuilt::synth
