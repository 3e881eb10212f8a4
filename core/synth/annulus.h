// A flat ring (a disk when inner_radius is 0): the caps of cylinders and
// cone frustums, and the faces of flanges around their pipe.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "core/synth/surface.h"

namespace asbuilt::synth {

struct Annulus {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, outward
  double inner_radius = 0.0;
  double outer_radius = 0.0;

  double Area() const;
  // Hit parameter t in (t_min, t_max), if the ray crosses the ring.
  std::optional<double> Intersect(const Ray& ray) const;
  double Distance(const Eigen::Vector3d& p) const;
  Eigen::Vector3d Sample(Rng& rng) const;
};

}  // namespace asbuilt::synth
