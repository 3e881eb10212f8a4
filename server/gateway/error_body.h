// How the REST face reports a failed call: the HTTP status Google's mapping
// gives the gRPC code (server/api/status_mapping.h) and the body
//   {"error": {"code": 5, "status": "NOT_FOUND", "message": "..."}}
// where code is the gRPC code number and message the status message as the
// service wrote it (naming the field, id or file).
#pragma once

#include <grpcpp/support/status.h>

#include <string>
#include <string_view>

namespace asbuilt::gateway {

// "NOT_FOUND", "INVALID_ARGUMENT", ... ("UNKNOWN" outside the 17 codes).
std::string_view GrpcCodeName(grpc::StatusCode code);

std::string ErrorJson(const grpc::Status& status);

// For failures the gateway itself detects (404 route, 405, 413, 415): the
// gRPC code a service would have used beside the HTTP status it maps to
// differently or not at all.
std::string ErrorJson(int http_status, const std::string& message);

}  // namespace asbuilt::gateway
