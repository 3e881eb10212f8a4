#include "core/synth/surface.h"

#include <cmath>

namespace asbuilt::synth {

void Surface::SampleSurface(Rng& rng, double density, std::vector<SurfaceSample>& out) const {
  if (!(density > 0.0)) return;
  SampleCount(rng, rng.StochasticRound(Area() * density), out);
}

Eigen::Vector3d AnyPerpendicular(const Eigen::Vector3d& n) {
  // Cross with the axis least aligned with n: never near-parallel.
  const Eigen::Vector3d a = std::abs(n.x()) < 0.6 ? Eigen::Vector3d::UnitX()
                            : std::abs(n.y()) < 0.6 ? Eigen::Vector3d::UnitY()
                                                    : Eigen::Vector3d::UnitZ();
  return n.cross(a).normalized();
}

}  // namespace asbuilt::synth
