// Validation of a SubmitJobRequest before it is queued: every field a client
// sets is checked for absurd values (negative sizes, NaN, k out of range,
// unknown enum values), and the request's shape for its job type (one
// primary input, the seed groups the type needs, required secondary inputs).
// The first problem found is returned as kInvalidArgument naming the field
// path, e.g. "params.preprocess.voxel_size: must be >= 0 (m), got -1".
//
// What needs the store (does the dataset exist, is it of the right kind) is
// checked later, by the job service, as NOT_FOUND / FAILED_PRECONDITION.
#pragma once

#include "core/common/error.h"

namespace asbuilt::v1 {
class SubmitJobRequest;  // asbuilt/v1/jobs.pb.h
}

namespace asbuilt::api {

Status ValidateJobParams(const v1::SubmitJobRequest& request);

}  // namespace asbuilt::api
