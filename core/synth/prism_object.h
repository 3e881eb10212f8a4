// Adds a prism as one scene object with its planar ground truth: face planes
// (ids as PrismSurface parts), the 3n edges with their face pairs, the 2n
// corners with their face triples, re-entrant flags from the section's
// reflex vertices, and which faces rest on the ground.
#pragma once

#include <string>

#include "core/synth/prism_surface.h"
#include "core/synth/scene.h"

namespace asbuilt::synth {

struct PrismPlacement {
  Ring2d section;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  Eigen::Vector3d u_axis = Eigen::Vector3d::UnitY();
  double length = 1.0;
};

// A face counts as on the ground when it faces down (n.z < -0.999) and all
// its vertices lie within 1e-6 m of scene.ground_z(). Faces are named
// "start_cap", "end_cap", "side_<i>", and "bottom" for the ground faces.
Result<int32_t> AddPrismObject(Scene& scene, ObjectType type, std::string name, const Material& material,
                               const PrismPlacement& placement);

// The truth of a prism in the local frame (used by AddPrismObject).
void FillPrismTruth(const PrismSurface& prism, double ground_z, ObjectTruth& truth);

}  // namespace asbuilt::synth
