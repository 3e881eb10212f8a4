// Butt-welding fitting dimensions a scan cannot show (ASME B16.9): where an
// equal tee's run ends, measured from the branch axis (centre-to-end C),
// and how tight a long-radius elbow bends (centre-to-end A of a 90 deg LR
// elbow = its centre-line radius). Fitting uses them as priors where the
// surface does not tell: a tee's run continues the pipe at the same radius,
// and an elbow's first centimetres leave the cylinder below the noise.
#pragma once

#include <optional>

#include "core/catalog/pipe_catalog.h"

namespace asbuilt::catalog {

struct ButtWeldFitting {
  const PipeSize* size = nullptr;   // the ASME B36.10M size it is for (default catalog)
  double tee_centre_to_end_m = 0.0;  // B16.9 straight tee, C
  double lr_elbow_radius_m = 0.0;    // B16.9 90 deg long-radius elbow, A (1.5 x NPS from NPS 3/4)
};

// For the ASME B36.10M size (NPS 1/2 .. 48) whose outside diameter is
// nearest to `outside_diameter_m`, when within 10 % of it (EN 10220 sizes
// land on the NPS of about the same diameter, as EN 10253 fittings follow
// B16.9); nullopt otherwise or for a non-finite diameter.
std::optional<ButtWeldFitting> ButtWeldFittingFor(double outside_diameter_m);

}  // namespace asbuilt::catalog
