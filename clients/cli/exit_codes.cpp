#include "clients/cli/exit_codes.h"

namespace asbuilt::cli {

ExitCode ExitCodeForStatus(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return ExitCode::kOk;
    case grpc::StatusCode::NOT_FOUND:
      return ExitCode::kNotFound;
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::FAILED_PRECONDITION:
    case grpc::StatusCode::OUT_OF_RANGE:
    case grpc::StatusCode::ALREADY_EXISTS:
      return ExitCode::kInvalidArgument;
    case grpc::StatusCode::UNAUTHENTICATED:
    case grpc::StatusCode::PERMISSION_DENIED:
      return ExitCode::kUnauthenticated;
    case grpc::StatusCode::UNAVAILABLE:
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return ExitCode::kUnavailable;
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return ExitCode::kResourceExhausted;
    case grpc::StatusCode::DATA_LOSS:
      return ExitCode::kDataError;
    default:  // CANCELLED, UNKNOWN, ABORTED, UNIMPLEMENTED, INTERNAL
      return ExitCode::kFailure;
  }
}

ExitCode ExitCodeForJobState(v1::JobState state) {
  return state == v1::JOB_STATE_SUCCEEDED ? ExitCode::kOk : ExitCode::kFailure;
}

std::string_view StatusCodeName(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK: return "OK";
    case grpc::StatusCode::CANCELLED: return "CANCELLED";
    case grpc::StatusCode::UNKNOWN: return "UNKNOWN";
    case grpc::StatusCode::INVALID_ARGUMENT: return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED: return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND: return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS: return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED: return "PERMISSION_DENIED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED: return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION: return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED: return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE: return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED: return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL: return "INTERNAL";
    case grpc::StatusCode::UNAVAILABLE: return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS: return "DATA_LOSS";
    case grpc::StatusCode::UNAUTHENTICATED: return "UNAUTHENTICATED";
    default: return "UNKNOWN";
  }
}

std::string_view ExitCodesHelp() {
  return "Exit status:\n"
         "  0  ok (for watch/submit --watch/run: the job succeeded)\n"
         "  1  the job failed or was cancelled, or another failure\n"
         "  2  usage error (unknown flag, missing argument)\n"
         "  3  not found (dataset, job, artifact or local file)\n"
         "  4  invalid argument (INVALID_ARGUMENT, FAILED_PRECONDITION)\n"
         "  5  unauthenticated or permission denied\n"
         "  6  server unavailable (or the --timeout passed)\n"
         "  7  resource exhausted (size limit, quota)\n"
         "  8  data error (checksum mismatch, malformed data from the server)\n"
         "Errors go to stderr as \"asbuilt: <gRPC code>: <message>\".";
}

}  // namespace asbuilt::cli
