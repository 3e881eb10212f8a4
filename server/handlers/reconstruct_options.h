// ReconstructParams (proto/asbuilt/v1/job_params.proto) -> the core
// pipeline's options, with the documented defaults for fields left at 0.
// The ranges are checked by server/api/job_params_checks.cpp when the job
// is submitted.
#pragma once

#include "asbuilt/v1/job_params.pb.h"
#include "core/reconstruction/reconstruction_pipeline.h"

namespace asbuilt::handlers {

reconstruction::ReconstructionOptions ReconstructOptionsFrom(const v1::ReconstructParams& params, int threads);

}  // namespace asbuilt::handlers
