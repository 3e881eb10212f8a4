// What every request handler of the gateway shares (internal: includes
// httplib.h, so only the gateway's own .cpp files and tests include it).
#pragma once

#include <httplib.h>

#include <grpcpp/generic/generic_stub.h>

#include <chrono>
#include <functional>
#include <optional>
#include <string>

#include "server/gateway/call_metadata.h"
#include "server/gateway/cors_policy.h"
#include "server/gateway/forwarded_call.h"
#include "server/gateway/gateway_metrics.h"
#include "server/gateway/static_files.h"

namespace asbuilt::gateway {

struct GatewayContext {
  GatewayContext(std::shared_ptr<grpc::Channel> channel, std::vector<std::string> cors_origins)
      : stub(std::move(channel)), cors(std::move(cors_origins)) {}

  grpc::GenericStub stub;
  CallRegistry calls;
  CorsPolicy cors;
  GatewayMetrics metrics;
  std::optional<StaticFiles> static_files;
  std::function<std::string()> metrics_text;
  size_t max_body_bytes = 0;
  std::chrono::seconds unary_deadline{120};
};

// The request's headers as a list (for CallSetupFromHeaders).
HeaderList HeadersOf(const httplib::Request& request);

// Answers with the REST error body for `status` (HTTP code from the
// gRPC code).
void RespondError(httplib::Response& response, const grpc::Status& status);
// Answers with a gateway-made error (route not found, wrong method, ...).
void RespondError(httplib::Response& response, int http_status, const std::string& message);

// Content-Type without parameters, lower-case ("application/json").
std::string MediaTypeOf(const httplib::Request& request);

}  // namespace asbuilt::gateway
