// Clutter lying around a precast yard, so photos of a component also show
// what a real yard has beside it (and a reconstruction has to ignore):
// timber crates, stacks of dunnage, steel drums and traffic cones, standing
// on the ground at random positions and yaw, kept `clearance_m` away from
// the objects already in the scene, its default stations and each other. Truth type
// kClutter (crates and dunnage as prisms with planar truth, drums as
// cylinders).
#pragma once

#include <Eigen/Geometry>

#include "core/common/error.h"
#include "core/synth/rng.h"

namespace asbuilt::synth {

class Scene;

// Adds `count` items inside `area` (local x, y) and within 5 m of the box of
// the objects already there, on scene.ground_z(), before
// Finalize(). Items that find no free place after 200 tries are left out
// (a crowded area gets fewer). Returns how many were placed;
// kInvalidArgument for a count outside [0, 1000] or an empty area.
Result<int> AddYardClutter(Scene& scene, const Eigen::AlignedBox2d& area, int count, double clearance_m, Rng& rng);

}  // namespace asbuilt::synth
