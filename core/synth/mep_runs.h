// The MEP runs of the ceiling: round pipe runs and rectangular duct runs,
// each a main line along the floor's x or y (stock-length segments, tees
// with equal or reduced branches, a concentric reducer on pipe mains, an
// elbow and a tail at the end) with branches (straight, optionally reduced,
// optionally turned by an elbow). Mains and branches are routed clear of
// the structure and of each other (MepRunRouter), at heights inside the MEP
// zone, until about `target_components` components are placed.
#pragma once

#include "core/synth/mep_layout.h"
#include "core/synth/rng.h"

namespace asbuilt::synth {

void PlanMepRuns(MepLayout& layout, int target_components, Rng& rng);

// Hangers every 1.5..3 m along each horizontal segment (ducts closer), where
// the rods stay clear of the other runs.
void PlanMepHangers(MepLayout& layout, Rng& rng);

}  // namespace asbuilt::synth
