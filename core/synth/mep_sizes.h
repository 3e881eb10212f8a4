// The sizes the MEP ceiling is designed with: round steel pipes from the
// catalog (ASME B36.10M NPS 2..8, with ASME B16.9 long-radius elbow radii and
// straight-tee centre-to-end dimensions from catalog/fitting_dimensions.h)
// and rectangular ducts (300x200 .. 800x400 mm, mitred elbows).
#pragma once

#include <string>
#include <vector>

#include "core/bim/design_model.h"

namespace asbuilt::synth {

struct MepSize {
  bim::DesignSection section;
  std::string nominal;              // "NPS 4", "600x300"
  double nominal_diameter_m = 0.0;  // pipes: NPS x 25.4 mm; ducts: NaN
  double elbow_radius = 0.0;        // pipes: B16.9 LR centre-line radius; ducts: 0 (mitred)
  double tee_centre_to_end = 0.0;   // pipes: B16.9 C; ducts: 0 (from the sections, see the router)
  bool duct() const { return section.shape == bim::SectionShape::kRectangular; }
};

// Ascending outside diameter.
const std::vector<MepSize>& MepPipeSizes();
// Ascending width, then height.
const std::vector<MepSize>& MepDuctSizes();

// B16.9 concentric reducer length H, close enough for geometry: 0.05 m + half
// the larger outside diameter (the pipe rack's reducers use the same rule).
double ConcentricReducerLength(const MepSize& large, const MepSize& small);

}  // namespace asbuilt::synth
