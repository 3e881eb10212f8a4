// Where to put n scanner stations for a generated scene (local frame).
#pragma once

#include <vector>

#include "core/synth/scene.h"

namespace asbuilt::synth {

// n <= the scene's default count: its first n defaults. More: for the pipe
// rack, n evenly spaced along the line through its defaults (in front of the
// rack, the wall is behind it); for other scenes, n on a ring around the
// objects at tripod height (1.6 m above the ground), 3 m outside them.
std::vector<Eigen::Vector3d> SuggestStations(const Scene& scene, int n);

}  // namespace asbuilt::synth
