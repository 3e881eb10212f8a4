// Plans the designed floor: dimensions and MEP zone from the options, the
// structure (mep_structure.h), the runs (mep_runs.h) and their hangers.
#pragma once

#include "core/synth/mep_ceiling_scene.h"
#include "core/synth/mep_layout.h"

namespace asbuilt::synth {

// The MEP zone spans from 0.95 m below to 5 cm under the beams' soffit
// (2.6 .. 3.55 m for a 4 m storey); routing keeps 2 x max_shift + 5 cm
// between runs and max_shift + 5 cm to the structure.
MepLayout PlanMepLayout(const MepCeilingOptions& options, uint64_t seed);

}  // namespace asbuilt::synth
