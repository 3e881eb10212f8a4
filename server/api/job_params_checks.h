// Per-job-type parameter checks behind ValidateJobParams (job_validation.h).
// Each takes the message and the path it sits at ("params.preprocess") and
// returns the first problem as kInvalidArgument naming the full field path.
#pragma once

#include <string>

#include "asbuilt/v1/job_params.pb.h"
#include "core/common/error.h"

namespace asbuilt::api {

// An input reference: exactly one of dataset_id / artifact, well formed.
Status CheckJobInput(const std::string& path, const v1::JobInput& input);

Status CheckReconstructParams(const std::string& path, const v1::ReconstructParams& params);
Status CheckPreprocessParams(const std::string& path, const v1::PreprocessParams& params);
Status CheckSegmentParams(const std::string& path, const v1::SegmentParams& params);
Status CheckFitPipesParams(const std::string& path, const v1::FitPipesParams& params);
Status CheckMeasureParams(const std::string& path, const v1::MeasureParams& params);
Status CheckBimUpdateParams(const std::string& path, const v1::BimUpdateParams& params);

}  // namespace asbuilt::api
