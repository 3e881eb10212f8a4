// Step 4 of ExtractMepComponents: the fittings between the straight pieces
// of one instance, from how the pieces' ends meet.
//  - Coaxial pieces of one size facing each other across a gap (a shadow)
//    are one piece.
//  - Tee: a piece's end at the side of another, its axis meeting the
//    other's across it, inside the other's extent (the run continues past
//    the branch): the run is split at the branch axis.
//  - Elbow: two free ends of one size whose axes meet at an angle ahead of
//    both ends (greedy, nearest first).
//  - Reducer: two coaxial free ends facing each other with different sizes.
// Then every leg is trimmed (never extended) to end at the fitting's
// centre-to-port distance: the nearest design fitting of that kind
// (design_priors.h), else ASME B16.9 (long-radius elbow, straight tee), else
// the geometry (a duct elbow's corner at the other leg's half width). A
// fitting none of whose legs survives the trimming is dropped.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/bim/design_model.h"
#include "core/bim_scan/design_priors.h"
#include "core/bim_scan/straight_piece.h"

namespace asbuilt::bim_scan {

struct Junction {
  bim::FittingKind kind = bim::FittingKind::kOther;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // local
  std::vector<int> pieces;                           // legs (indices into the pieces)
  std::vector<double> leg_offsets;                   // centre to each leg's end (m)
  double reach = 0.0;                                // radius around the centre its surface lies in
  bool from_design = false;                          // leg offsets from the design's fitting
};

// Modifies `pieces` (merges, splits, trims; pieces trimmed to nothing get
// t1 <= t0 and belong to no junction). `tolerance`: the measured noise
// band (m).
std::vector<Junction> FindJunctions(std::vector<StraightPiece>& pieces, const MepPriors& priors,
                                    double tolerance);

}  // namespace asbuilt::bim_scan
