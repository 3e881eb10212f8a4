#include "core/synth/mep_design_layout.h"

#include "core/synth/mep_runs.h"
#include "core/synth/mep_structure.h"

namespace asbuilt::synth {

MepLayout PlanMepLayout(const MepCeilingOptions& options, uint64_t seed) {
  MepLayout layout;
  layout.width = options.width_m;
  layout.depth = options.depth_m;
  layout.storey_height = options.storey_height_m;
  layout.beam_depth = 0.4;
  layout.zone_top = layout.storey_height - layout.beam_depth - 0.05;
  layout.zone_bottom = layout.zone_top - 0.95;
  layout.run_clearance = options.max_shift_m + 0.05;
  layout.structure_clearance = options.max_shift_m + 0.05;
  layout.design.schema = "IFC4";
  Rng structure_rng(DeriveSeed(seed, 0x6d6570ULL, 1));
  AddMepStructure(layout, structure_rng);
  Rng run_rng(DeriveSeed(seed, 0x6d6570ULL, 2));
  PlanMepRuns(layout, options.components, run_rng);
  Rng hanger_rng(DeriveSeed(seed, 0x6d6570ULL, 3));
  PlanMepHangers(layout, hanger_rng);
  return layout;
}

}  // namespace asbuilt::synth
