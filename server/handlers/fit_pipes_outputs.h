// The artifacts of a fit_pipes job from its fitted pipes: report.json (the
// schema in docs/jobs-fit-pipes.md), pipes.step (one cylinder solid per
// segment, named <id> or <id>.<n>, in the dataset's coordinates, metres),
// pipes.ifc (IFC4 IfcPipeSegment per segment with the nominal size in a
// property set) and inliers.ply (the prepared cloud coloured by pipe).
#pragma once

#include <vector>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "server/handlers/fitted_pipe.h"
#include "server/handlers/fitting_preparation.h"
#include "server/handlers/job_inputs.h"
#include "server/jobs/job_handler.h"

namespace asbuilt::handlers {

// "P7" for a pipe of one segment, "P7.1", "P7.2", ... for several.
std::string SegmentName(const FittedPipe& pipe, size_t segment);

Status WriteFitPipesOutputs(jobs::JobContext& context, const PreparedCloud& prepared, const ResolvedInput& input,
                            const std::vector<FittedPipe>& pipes, const Progress& progress);

}  // namespace asbuilt::handlers
