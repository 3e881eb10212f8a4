// The building around the MEP ceiling: floor slab, perimeter walls, columns
// on an irregular grid, an off-centre core (or, on a floor too small for
// one, an interior partition wall), beams under the slab along the column
// lines, the ceiling slab, and floor clutter. Irregular spacing and the
// off-centre core keep the layout asymmetric, which the scan-to-design
// registration relies on.
#pragma once

#include "core/synth/mep_layout.h"
#include "core/synth/rng.h"

namespace asbuilt::synth {

// Fills layout.design.structure (kSlab floor and ceiling, kWall, kColumn,
// kBeam), layout.obstacles and layout.clutter. layout.width, depth,
// storey_height and beam_depth must be set.
void AddMepStructure(MepLayout& layout, Rng& rng);

}  // namespace asbuilt::synth
