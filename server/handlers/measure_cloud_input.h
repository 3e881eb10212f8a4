// The point cloud of a measure or segment job's input, read with
// non-finite points dropped (no plane or cluster has use for them); errors
// name the input.
#pragma once

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "server/handlers/job_inputs.h"

namespace asbuilt::handlers {

Result<PointCloud> ReadInputCloud(const ResolvedInput& input, const Progress& progress);

}  // namespace asbuilt::handlers
