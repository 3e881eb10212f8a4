// The artifacts of a reconstruct job: dense.ply (the dense cloud; ENU
// metres with "comment crs ENU:lat,lon,h" when georeferenced), sparse.ply
// (COLMAP's points), cameras.json (poses), report.json; and the dense cloud
// registered as a point-cloud dataset ("<image set> (dense)"), so measure
// and the other jobs take it as any upload.
#pragma once

#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/reconstruction/reconstruction_pipeline.h"
#include "server/handlers/job_inputs.h"
#include "server/jobs/job_handler.h"

namespace asbuilt::handlers {

Status WriteReconstructOutputs(jobs::JobContext& context, const ResolvedInput& input,
                               const reconstruction::ReconstructionResult& result,
                               const std::vector<std::string>& skipped, double seconds_so_far,
                               const Progress& progress);

}  // namespace asbuilt::handlers
