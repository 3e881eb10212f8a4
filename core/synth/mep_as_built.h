// The as-built variant of a designed MEP ceiling: what was installed, with
// the deviations a site survey finds. Some runs are shifted rigidly by
// min..max shift (some mostly horizontally, some mostly vertically); one pipe
// run is rerouted (an extra offset: two vertical elbows and a riser inserted
// at a joint of its main, everything downstream lowered; the downstream
// components keep their design identity, status kRerouted, the inserted ones
// are kExtra); one design segment is not installed (kMissing); one segment
// that is not in the design is installed on hangers of its own (kExtra).
// Local frame, like the layout.
#pragma once

#include <vector>

#include "core/common/error.h"
#include "core/synth/mep_ceiling_scene.h"
#include "core/synth/mep_layout.h"
#include "core/synth/rng.h"

namespace asbuilt::synth {

struct MepAsBuiltComponent {
  bim::DesignComponent geometry;  // as built, local frame (for kMissing: the design)
  MepTruthStatus status = MepTruthStatus::kAsDesigned;
  int design_index = -1;          // -1 for extras
  int run = -1;                   // -1 for the standalone extra segment
  std::string nominal;
};

struct MepAsBuilt {
  std::vector<MepAsBuiltComponent> components;  // design order, then extras
  std::vector<Eigen::Vector3d> run_shift;       // per run, zero when not moved
  std::vector<bim::StructuralElement> hangers;  // installed hanger boxes (rods, struts)
  int rerouted_run = -1;
  int missing = -1;                             // index of the missing component
};

// kInternal when a requested deviation finds no place (the caller retries
// with another layout).
Result<MepAsBuilt> ApplyMepDeviations(const MepLayout& layout, const MepCeilingOptions& options, Rng& rng);

}  // namespace asbuilt::synth
