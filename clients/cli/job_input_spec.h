// The command line's spelling of a job input: "ds_..." is an uploaded
// dataset, "job_...:NAME" is artifact NAME of another job (a dependency).
#pragma once

#include <grpcpp/support/status.h>

#include <string>
#include <string_view>

#include "asbuilt/v1/common.pb.h"

namespace asbuilt::cli {

// INVALID_ARGUMENT naming the text and both accepted forms otherwise.
grpc::Status ParseJobInput(std::string_view text, v1::JobInput* input);

// "ds_..." or "job_...:NAME", the inverse of ParseJobInput (for summaries).
std::string FormatJobInput(const v1::JobInput& input);

}  // namespace asbuilt::cli
