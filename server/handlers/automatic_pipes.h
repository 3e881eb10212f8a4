// The fit_pipes job's automatic mode (issue 4, step 8): no seed picks, every
// cylinder in the prepared cloud (core/fitting/cylinder_detection.h:
// efficient RANSAC, refinement, merging of coaxial pieces), each snapped to
// the catalog and trimmed like a picked pipe, so the outputs and the report
// are the same as for picks. Detections are named A1, A2, ... by size
// (most inliers first).
#pragma once

#include <vector>

#include "asbuilt/v1/job_params.pb.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/fitting/catalog_snap.h"
#include "server/handlers/fitted_pipe.h"
#include "server/handlers/fitting_preparation.h"

namespace asbuilt::handlers {

Result<std::vector<FittedPipe>> DetectPipes(const PreparedCloud& prepared, const v1::FitPipesParams& params,
                                            const SnapOptions& snap, int threads, const Progress& progress);

}  // namespace asbuilt::handlers
