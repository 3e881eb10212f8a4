// The names job types go by outside protobuf: "fit_pipes" for
// JOB_TYPE_FIT_PIPES. The store, the handlers, the CLI and the docs use them.
#pragma once

#include <string>
#include <string_view>

#include "asbuilt/v1/jobs.pb.h"

namespace asbuilt::api {

// "" for JOB_TYPE_UNSPECIFIED and values this build does not know.
std::string JobTypeName(v1::JobType type);
// JOB_TYPE_UNSPECIFIED for a name that is no job type.
v1::JobType ParseJobTypeName(std::string_view name);
// "reconstruct, preprocess, segment, fit_pipes, measure, bim_update".
std::string AllJobTypeNames();

}  // namespace asbuilt::api
