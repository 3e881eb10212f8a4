#include "server/gateway/error_body.h"

#include <nlohmann/json.hpp>

#include <array>

namespace asbuilt::gateway {
namespace {

constexpr std::array<std::string_view, 17> kCodeNames = {
    "OK",        "CANCELLED",          "UNKNOWN",         "INVALID_ARGUMENT",  "DEADLINE_EXCEEDED",
    "NOT_FOUND", "ALREADY_EXISTS",     "PERMISSION_DENIED", "RESOURCE_EXHAUSTED", "FAILED_PRECONDITION",
    "ABORTED",   "OUT_OF_RANGE",       "UNIMPLEMENTED",   "INTERNAL",          "UNAVAILABLE",
    "DATA_LOSS", "UNAUTHENTICATED"};

// The gRPC code that best describes a failure the gateway found before any
// call was made.
grpc::StatusCode CodeForHttpStatus(int http_status) {
  switch (http_status) {
    case 400: return grpc::StatusCode::INVALID_ARGUMENT;
    case 401: return grpc::StatusCode::UNAUTHENTICATED;
    case 403: return grpc::StatusCode::PERMISSION_DENIED;
    case 404: return grpc::StatusCode::NOT_FOUND;
    case 405: return grpc::StatusCode::UNIMPLEMENTED;
    case 413: return grpc::StatusCode::RESOURCE_EXHAUSTED;
    case 415: return grpc::StatusCode::INVALID_ARGUMENT;
    case 416: return grpc::StatusCode::OUT_OF_RANGE;
    case 429: return grpc::StatusCode::RESOURCE_EXHAUSTED;
    case 431: return grpc::StatusCode::RESOURCE_EXHAUSTED;
    case 503: return grpc::StatusCode::UNAVAILABLE;
    case 504: return grpc::StatusCode::DEADLINE_EXCEEDED;
    default: return http_status >= 500 ? grpc::StatusCode::INTERNAL : grpc::StatusCode::UNKNOWN;
  }
}

std::string Render(grpc::StatusCode code, const std::string& message) {
  const nlohmann::json body = {{"error",
                                {{"code", static_cast<int>(code)},
                                 {"status", std::string(GrpcCodeName(code))},
                                 {"message", message}}}};
  // Replace invalid UTF-8 rather than throw: a message may quote client bytes.
  return body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace

std::string_view GrpcCodeName(grpc::StatusCode code) {
  const auto index = static_cast<size_t>(code);
  return index < kCodeNames.size() ? kCodeNames[index] : std::string_view("UNKNOWN");
}

std::string ErrorJson(const grpc::Status& status) {
  return Render(status.error_code(), status.error_message());
}

std::string ErrorJson(int http_status, const std::string& message) {
  return Render(CodeForHttpStatus(http_status), message);
}

}  // namespace asbuilt::gateway
