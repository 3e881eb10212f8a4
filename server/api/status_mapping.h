// One table from the core's ErrorCode to the API's status codes, so every
// service (and the REST gateway) reports a failure the same way.
//
// Choices where the mapping is not obvious:
// - kInvalidData and kUnsupportedFormat -> INVALID_ARGUMENT: the client sent
//   a file it can fix (repair, convert). UNIMPLEMENTED is kept for RPCs the
//   server lacks, which clients read as "wrong server version".
// - kIoError -> UNAVAILABLE: the server's OS refused a read or write (disk
//   full, EIO); the request was fine and may succeed when retried later.
// - kDegenerate -> FAILED_PRECONDITION: valid input the method cannot use
//   (one plane, collinear picks); resending it unchanged will fail again.
// HTTP follows Google's mapping of gRPC codes (google/rpc/code.proto), so the
// gateway can derive it from the gRPC status alone.
#pragma once

#include <grpcpp/support/status.h>

#include <string_view>

#include "asbuilt/v1/common.pb.h"
#include "core/common/error.h"

namespace asbuilt::api {

grpc::StatusCode ToGrpcCode(ErrorCode code);
// The error's message becomes the status message unchanged.
grpc::Status ToGrpcStatus(const Error& error);
grpc::Status ToGrpcStatus(const Status& status);  // OK for an ok Status

// 200 for OK, 400 INVALID_ARGUMENT/FAILED_PRECONDITION/OUT_OF_RANGE, 401, 403,
// 404, 409 ALREADY_EXISTS/ABORTED, 429 RESOURCE_EXHAUSTED, 499 CANCELLED,
// 500, 501, 503, 504.
int HttpStatusFromGrpc(grpc::StatusCode code);
int HttpStatusFor(ErrorCode code);

v1::ErrorCode ToProtoErrorCode(ErrorCode code);
// Fills the API's ErrorInfo of a failed job.
void FillErrorInfo(const Error& error, std::string_view stage, v1::ErrorInfo* info);

}  // namespace asbuilt::api
