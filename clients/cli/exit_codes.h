// The exit status of every `asbuilt` command, so scripts can branch on the
// reason of a failure without parsing messages. The numbers are part of the
// CLI's interface (docs/cli.md, `asbuilt --help`): never renumber them.
#pragma once

#include <grpcpp/support/status.h>

#include <string_view>

#include "asbuilt/v1/jobs.pb.h"

namespace asbuilt::cli {

enum class ExitCode : int {
  kOk = 0,
  kFailure = 1,            // the job failed or was cancelled, or anything not listed below
  kUsage = 2,              // bad command line (unknown flag, missing argument)
  kNotFound = 3,           // unknown dataset, job, artifact or local file
  kInvalidArgument = 4,    // INVALID_ARGUMENT, FAILED_PRECONDITION, OUT_OF_RANGE
  kUnauthenticated = 5,    // UNAUTHENTICATED, PERMISSION_DENIED
  kUnavailable = 6,        // the server cannot be reached (UNAVAILABLE, DEADLINE_EXCEEDED)
  kResourceExhausted = 7,  // size limit or quota
  kDataError = 8,          // checksum mismatch or malformed data from the server (DATA_LOSS)
};

inline int ToInt(ExitCode code) { return static_cast<int>(code); }

ExitCode ExitCodeForStatus(grpc::StatusCode code);
// A final job state: SUCCEEDED -> kOk, FAILED / CANCELLED -> kFailure.
ExitCode ExitCodeForJobState(v1::JobState state);

// "NOT_FOUND", "INVALID_ARGUMENT", ... as gRPC spells them.
std::string_view StatusCodeName(grpc::StatusCode code);

// The table of exit codes for `asbuilt --help`.
std::string_view ExitCodesHelp();

}  // namespace asbuilt::cli
