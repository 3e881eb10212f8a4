#include "server/api/status_mapping.h"

#include <string>

namespace asbuilt::api {

grpc::StatusCode ToGrpcCode(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument: return grpc::StatusCode::INVALID_ARGUMENT;
    case ErrorCode::kAlreadyExists: return grpc::StatusCode::ALREADY_EXISTS;
    case ErrorCode::kFailedPrecondition: return grpc::StatusCode::FAILED_PRECONDITION;
    case ErrorCode::kResourceExhausted: return grpc::StatusCode::RESOURCE_EXHAUSTED;
    case ErrorCode::kUnauthenticated: return grpc::StatusCode::UNAUTHENTICATED;
    case ErrorCode::kPermissionDenied: return grpc::StatusCode::PERMISSION_DENIED;
    case ErrorCode::kInvalidData: return grpc::StatusCode::INVALID_ARGUMENT;
    case ErrorCode::kUnsupportedFormat: return grpc::StatusCode::INVALID_ARGUMENT;
    case ErrorCode::kNotFound: return grpc::StatusCode::NOT_FOUND;
    case ErrorCode::kIoError: return grpc::StatusCode::UNAVAILABLE;
    case ErrorCode::kDegenerate: return grpc::StatusCode::FAILED_PRECONDITION;
    case ErrorCode::kCancelled: return grpc::StatusCode::CANCELLED;
    case ErrorCode::kInternal: return grpc::StatusCode::INTERNAL;
  }
  return grpc::StatusCode::INTERNAL;  // a value outside the enum is a bug
}

grpc::Status ToGrpcStatus(const Error& error) {
  return grpc::Status(ToGrpcCode(error.code), error.message);
}

grpc::Status ToGrpcStatus(const Status& status) {
  return status.ok() ? grpc::Status::OK : ToGrpcStatus(status.error());
}

int HttpStatusFromGrpc(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK: return 200;
    case grpc::StatusCode::CANCELLED: return 499;  // client closed request
    case grpc::StatusCode::UNKNOWN: return 500;
    case grpc::StatusCode::INVALID_ARGUMENT: return 400;
    case grpc::StatusCode::DEADLINE_EXCEEDED: return 504;
    case grpc::StatusCode::NOT_FOUND: return 404;
    case grpc::StatusCode::ALREADY_EXISTS: return 409;
    case grpc::StatusCode::PERMISSION_DENIED: return 403;
    case grpc::StatusCode::UNAUTHENTICATED: return 401;
    case grpc::StatusCode::RESOURCE_EXHAUSTED: return 429;
    case grpc::StatusCode::FAILED_PRECONDITION: return 400;
    case grpc::StatusCode::ABORTED: return 409;
    case grpc::StatusCode::OUT_OF_RANGE: return 400;
    case grpc::StatusCode::UNIMPLEMENTED: return 501;
    case grpc::StatusCode::INTERNAL: return 500;
    case grpc::StatusCode::UNAVAILABLE: return 503;
    case grpc::StatusCode::DATA_LOSS: return 500;
    default: return 500;  // DO_NOT_USE and values from a newer gRPC
  }
}

int HttpStatusFor(ErrorCode code) { return HttpStatusFromGrpc(ToGrpcCode(code)); }

v1::ErrorCode ToProtoErrorCode(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument: return v1::ERROR_CODE_INVALID_ARGUMENT;
    case ErrorCode::kAlreadyExists: return v1::ERROR_CODE_ALREADY_EXISTS;
    case ErrorCode::kFailedPrecondition: return v1::ERROR_CODE_FAILED_PRECONDITION;
    case ErrorCode::kResourceExhausted: return v1::ERROR_CODE_RESOURCE_EXHAUSTED;
    case ErrorCode::kUnauthenticated: return v1::ERROR_CODE_UNAUTHENTICATED;
    case ErrorCode::kPermissionDenied: return v1::ERROR_CODE_PERMISSION_DENIED;
    case ErrorCode::kInvalidData: return v1::ERROR_CODE_INVALID_DATA;
    case ErrorCode::kUnsupportedFormat: return v1::ERROR_CODE_UNSUPPORTED_FORMAT;
    case ErrorCode::kNotFound: return v1::ERROR_CODE_NOT_FOUND;
    case ErrorCode::kIoError: return v1::ERROR_CODE_IO_ERROR;
    case ErrorCode::kDegenerate: return v1::ERROR_CODE_DEGENERATE;
    case ErrorCode::kCancelled: return v1::ERROR_CODE_CANCELLED;
    case ErrorCode::kInternal: return v1::ERROR_CODE_INTERNAL;
  }
  return v1::ERROR_CODE_INTERNAL;
}

void FillErrorInfo(const Error& error, std::string_view stage, v1::ErrorInfo* info) {
  info->set_code(ToProtoErrorCode(error.code));
  info->set_reason(error.message);
  info->set_stage(std::string(stage));
}

}  // namespace asbuilt::api
