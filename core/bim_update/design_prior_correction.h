// Logic-based correction with design priors (the paper's section 2.4.2):
// a scan shows a pipe's axis to the millimetre but not where it ends, since
// the pipe runs into an elbow or tee whose first centimetres look like the
// pipe and are often hidden. The design knows each fitting's dimensions, so
// at every fitting the neighbouring as-built axes are intersected and the
// pipe ends are set from the fitting's centre-to-port distances:
// - elbow (horizontal or vertical): centre = where the two axes meet, each
//   end at the design's centre-to-end distance along its axis (scaled by
//   tan(theta/2) when the as-built bend angle differs from the design's);
// - tee: centre = where the branch axis meets the run axis, the three ends
//   at the design's run and branch centre-to-end distances;
// - reducer: centre between the two coaxial pieces, the ends at the design's
//   half-lengths.
// A segment end that takes several corrections gets their confidence-
// weighted mean along the axis. A seen end stands only where no fitting
// corrects it (an open end, or a fitting the design has but neither scan
// nor neighbours place): next to a fitting it is where classification
// stopped, short of the true end by the hidden part, a bound and not an
// estimate.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/bim/as_built_model.h"
#include "core/bim/design_model.h"
#include "core/bim_update/component_matching.h"
#include "core/common/error.h"

namespace asbuilt::bim {

struct CorrectionOptions {
  // A scanned section within this relative difference of the design's is
  // the design's size (the scan confirms it); beyond, the scanned size.
  double size_snap_tolerance = 0.1;
};

struct CorrectedComponent {
  bool present = false;    // matched or inferred
  bool placed = false;     // has as-built geometry (an inferred fitting may not)
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // segments: as-built axis ends, oriented like
  Eigen::Vector3d end = Eigen::Vector3d::Zero();    // the design's; fittings: centre in both
  DesignSection section;
  Eigen::Vector3d width_axis = Eigen::Vector3d::Zero();
  double confidence = 0.0;
  int corrections = 0;     // design-prior corrections applied to its ends / centre
  bool size_differs = false;  // the scanned section is not the design's
};

struct CorrectionResult {
  std::vector<CorrectedComponent> design;  // per DesignModel::components
  std::vector<CorrectedComponent> extra;   // per AsBuiltModel::segments (present only when unmatched)
};

Result<CorrectionResult> CorrectWithDesignPriors(const DesignModel& design, const AsBuiltModel& as_built,
                                                 const MatchResult& match,
                                                 const CorrectionOptions& options = {});

}  // namespace asbuilt::bim
