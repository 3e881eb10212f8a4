// The floor of a plant room or the ground of a yard: one horizontal
// rectangle at scene.ground_z(), a single face ("top", normal +z).
#pragma once

#include "core/synth/scene.h"

namespace asbuilt::synth {

Result<int32_t> AddGroundPlane(Scene& scene, ObjectType type, std::string name, const Material& material,
                               const Eigen::AlignedBox2d& extent);

}  // namespace asbuilt::synth
