// deviation.png of a bim_update job: the plan view (x east, y north, from
// above) of the design's structure outlines, every design component at
// its design position in thin grey and at its as-built position coloured
// by deviation (green within tolerance through yellow and orange to red at
// max_deviation), missing components dashed, extra ones magenta; with a
// legend, a scale bar and the summary counts.
#pragma once

#include <string>

#include "core/bim_update/bim_update_result.h"
#include "core/common/error.h"

namespace asbuilt::bim {

struct DeviationPlanOptions {
  int width_px = 1600;
  int height_px = 1100;
  double tolerance = 0.01;      // m: green up to here
  double max_deviation = 0.15;  // m: red from here
};

// The PNG's bytes. kInvalidArgument for absurd sizes; kInvalidData when
// there is nothing to draw.
Result<std::string> DrawDeviationPlan(const BimUpdateResult& result, const DeviationPlanOptions& options = {});

}  // namespace asbuilt::bim
