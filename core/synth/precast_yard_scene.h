// A precast yard: ground, precast girders with trapezoid sections, bent caps
// (inverted-T caps with corbel ledges, and hammerhead caps with girder seats:
// non-convex sections with re-entrant corners) standing on the ground, and
// rebar stubs projecting from their tops as clutter. Components are laid
// out on a grid with random yaw and size; every bottom face rests on the
// ground (truth: on_ground), so no sensor sees it or the ground under it.
//
// Local frame: ground at z = 0, components inside [0, 2 * cell_x] x
// [0, rows * cell_y]. Randomised by the seed.
#pragma once

#include "core/synth/scene.h"

namespace asbuilt::synth {

struct PrecastYardOptions {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  int beams = 2;           // trapezoid girders, [0, 40]
  int bent_caps = 2;       // alternating inverted-T and hammerhead, [0, 40]
  bool rebar = true;       // rebar stubs on the tops
  double rebar_spacing_m = 0.5;  // along the component, [0.1, 5]
  double max_yaw_deg = 12.0;     // random rotation about z, [0, 90]
  int clutter = 0;               // crates, dunnage, drums, cones around the components (yard_clutter.h), [0, 1000]
};

Result<Scene> BuildPrecastYard(const PrecastYardOptions& options, uint64_t seed);

}  // namespace asbuilt::synth
