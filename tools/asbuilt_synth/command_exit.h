// How every asbuilt-synth command ends: an error logged as the user reads
// it, exit 2 for a bad option (the message names it), 1 for anything else.
#pragma once

#include <spdlog/spdlog.h>

#include "core/common/error.h"

namespace asbuilt::tools {

inline int CommandExitCode(const Status& status) {
  if (status.ok()) return 0;
  spdlog::error("{}", status.error().ToString());
  return status.error().code == ErrorCode::kInvalidArgument ? 2 : 1;
}

}  // namespace asbuilt::tools
