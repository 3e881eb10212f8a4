// The job types this build of the server runs. Each handler reads its
// SubmitJobRequest (the JobRecord's params are the serialized request), its
// inputs (datasets or other jobs' artifacts), runs the core algorithm with the
// job's progress/cancel callback and writes its artifacts.
//
// A type whose algorithm has not landed yet is not registered: a job of that
// type is accepted by validation and then fails with "no handler on this
// server" (the scheduler's behaviour), never with a fake result.
#pragma once

#include "core/common/error.h"
#include "server/jobs/job_handler.h"

namespace asbuilt::handlers {

Status RegisterBuiltinHandlers(jobs::HandlerRegistry& registry);

}  // namespace asbuilt::handlers
