// The verdict on every design component and every extra scanned one, from
// the match and the corrected geometry: what the updated IFC gets
// (ComponentUpdate) and what the report says about it.
#pragma once

#include <string>
#include <vector>

#include "core/bim/as_built_model.h"
#include "core/bim/design_model.h"
#include "core/bim/ifc_update.h"
#include "core/bim_update/component_matching.h"
#include "core/bim_update/design_prior_correction.h"

namespace asbuilt::bim {

struct VerdictOptions {
  // A matched component whose as-built end points (or centre) lie within
  // this of the design's is confirmed and its geometry kept; beyond, it is
  // corrected (m).
  double confirm_tolerance = 0.01;
  std::string guid_key = "asbuilt";  // seeds the GlobalIds of extra components
};

struct ComponentVerdict {
  ComponentUpdate update;
  int design_index = -1;     // into DesignModel::components; -1 for extra
  int scanned_pieces = 0;    // scanned segments that make it up
  bool inferred = false;     // a fitting placed from its neighbours, not seen itself
  bool placed = false;       // has as-built geometry (false: present, position unknown)
  bool size_differs = false; // the scanned section is not the design's
  int corrections = 0;       // design-prior corrections applied
};

struct VerdictSummary {
  int confirmed = 0, corrected = 0, missing = 0, extra = 0;
  double mean_deviation = 0.0;  // over placed matched components, m
  double max_deviation = 0.0;
};

// One verdict per design component (same order), then one per extra
// scanned segment.
std::vector<ComponentVerdict> JudgeComponents(const DesignModel& design, const AsBuiltModel& as_built,
                                              const MatchResult& match, const CorrectionResult& corrected,
                                              const VerdictOptions& options = {});

VerdictSummary Summarise(const std::vector<ComponentVerdict>& verdicts);

}  // namespace asbuilt::bim
