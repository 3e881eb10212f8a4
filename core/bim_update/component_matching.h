// Which scanned segment and fitting is which design component: geometry
// (kind, size, direction, lateral distance and overlap along the design
// axis, after registration) scored, then reinforced by topology (a scanned
// segment's neighbours should be the design segment's neighbours), then
// assigned greedily from the best pair down. Tolerates missing and extra
// components: a design component with no compatible scanned one is
// missing, a scanned one with no compatible design one is extra; neither
// is forced onto a poor candidate.
//
// This is our equivalent of the paper's graph matching (VF2 in Boost) made
// tolerant: an exact subgraph isomorphism fails as soon as one fitting is
// not seen, while a scan always misses some; scoring pairs by geometry and
// by how many neighbours agree keeps the topology's say without that.
#pragma once

#include <vector>

#include "core/bim/as_built_model.h"
#include "core/bim/design_model.h"
#include "core/common/error.h"

namespace asbuilt::bim {

struct MatchOptions {
  double max_distance = 0.5;    // m; farther from its design candidate: unmatched (proto match_max_distance)
  double size_tolerance = 0.25; // relative section mismatch allowed (proto size_tolerance)
  double max_angle_deg = 15.0;  // axis direction mismatch allowed
  // A design segment left unmatched whose design neighbours were found may
  // match a scanned one up to this many times max_distance away when that
  // one is joined (within two scanned hops) to those neighbours' scanned
  // pieces: a rerouted run keeps its components.
  double reroute_factor = 3.0;
};

struct ComponentMatch {
  // Per design component: the scanned segments that make it up (segments;
  // several when occlusion split it), the scanned fitting (fittings), or
  // nothing. `inferred`: a fitting not seen itself but whose neighbours
  // were (its position follows from theirs).
  std::vector<int> segments;
  int fitting = -1;
  bool inferred = false;
  double confidence = 0.0;  // [0, 1]; 0 = missing
};

struct MatchResult {
  std::vector<ComponentMatch> design;       // one per DesignModel::components
  // Per AsBuiltModel::segments: the design segments it is (a scanned pipe
  // runs on through couplings and hidden fittings, so one scanned segment
  // may be several collinear design segments, each on its own stretch),
  // best first; empty = extra. design_of_segment: the first or -1.
  std::vector<std::vector<int>> designs_of_segment;
  std::vector<int> design_of_segment;
  std::vector<int> design_of_fitting;       // per AsBuiltModel::fittings: design index or -1
};

// kInvalidArgument for absurd options; kInvalidData for non-finite geometry.
Result<MatchResult> MatchToDesign(const DesignModel& design, const AsBuiltModel& as_built,
                                  const MatchOptions& options = {});

// Design neighbours of each component (from DesignModel::connections).
std::vector<std::vector<int>> DesignNeighbours(const DesignModel& design);

}  // namespace asbuilt::bim
