// report.json of a bim_update job (schema in docs/api-bim-update.md):
// {"units": "m", "design": {...}, "registration": {...}, "preprocessing":
// {...}, "summary": {...}, "components": [{"guid", "type", "status",
// "design": {...}, "as_built": {...}, "deviation", ...}], "classes": {...},
// "timings": {...}}. Coordinates are global (the design's frame), written
// with the digits that read back to the same double.
#pragma once

#include <string>

#include "core/bim_update/bim_update_result.h"

namespace asbuilt::bim {

std::string BimUpdateReportJson(const BimUpdateResult& result);

// "pipe_segment", "duct_fitting", ...; "elbow", "tee", ...
const char* DesignKindName(DesignKind kind);
const char* FittingKindName(FittingKind kind);

}  // namespace asbuilt::bim
