// report.json of a measure job (schema in docs/jobs-measure.md): units,
// the extraction, the segmentation counts, planes (id, equation [a, b, c, d]
// in the cloud's coordinates, inliers, area, rms), lines, edges (id [i, j],
// start, end, length, open, uncertainty), corners (id [i, j, k], point),
// dimensions, and with a design its checks with pass/fail. Positions are
// global (the input's own, possibly georeferenced, coordinates).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/measurement/component_measurement.h"
#include "core/measurement/design_check.h"

namespace asbuilt::handlers {

struct MeasureDesign {
  std::string source;  // how the design input is named
  DesignDimensions dimensions;
  ToleranceTable tolerances;
  std::vector<DesignCheck> checks;
};

Result<std::string> MeasureReportJson(const ComponentMeasurement& m, const std::string& input_name,
                                      const std::optional<MeasureDesign>& design);

}  // namespace asbuilt::handlers
