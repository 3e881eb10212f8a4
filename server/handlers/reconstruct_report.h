// report.json of a reconstruct job (schema in docs/jobs-reconstruct.md):
// images given / registered / without GPS, the ENU origin, the scale
// ("metric" with the factor and the GPS alignment residuals, or "unknown"),
// reprojection error, prior adjustment, point counts and per-stage times.
// And cameras.json: every photo's pose and GPS residuals.
#pragma once

#include <string>
#include <vector>

#include "core/reconstruction/reconstruction_pipeline.h"
#include "server/handlers/job_inputs.h"

namespace asbuilt::handlers {

struct ReconstructSummary {
  const ResolvedInput* input = nullptr;
  const reconstruction::ReconstructionResult* result = nullptr;
  std::vector<std::string> skipped;  // archive members not used
  std::string dense_dataset_id;      // the dense cloud registered as a dataset ("" when none)
  double total_seconds = 0.0;
};

std::string ReconstructReportJson(const ReconstructSummary& summary);
std::string CamerasJson(const reconstruction::ReconstructionResult& result);

}  // namespace asbuilt::handlers
