// report.json of a fit_pipes job: core's pipe report (core/fitting/
// pipe_report.h, schema in docs/algorithms-fitting-pipes.md: one entry per
// seed group in the dataset's own, georeferenced coordinates) plus the job's
// context: "input" {name, sha256, points}, "crs", "preparation" {cached,
// spacing, noise, regions}.
#pragma once

#include <string>
#include <vector>

#include "server/handlers/fitted_pipe.h"
#include "server/handlers/fitting_preparation.h"
#include "server/handlers/job_inputs.h"

namespace asbuilt::handlers {

Result<std::string> FitPipesReportJson(const PreparedCloud& prepared, const ResolvedInput& input,
                               const std::vector<FittedPipe>& pipes);

}  // namespace asbuilt::handlers
