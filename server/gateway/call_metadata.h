// What an HTTP request carries into the gRPC call: "authorization" and
// every "x-..." header (grpc-web clients put custom metadata there) become
// call metadata, and "grpc-timeout" becomes the call's deadline.
#pragma once

#include <grpcpp/support/status.h>

#include <chrono>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "server/gateway/forwarded_call.h"

namespace asbuilt::gateway {

using HeaderList = std::vector<std::pair<std::string, std::string>>;

// INVALID_ARGUMENT naming the header for a value gRPC would refuse
// (non-printable bytes, a "-bin" value that is not base64) or a malformed
// grpc-timeout. Header names are lower-cased. Hop-by-hop and gateway-only
// headers (x-grpc-web, x-user-agent) are not forwarded.
grpc::Status CallSetupFromHeaders(const HeaderList& headers, std::chrono::system_clock::time_point now,
                                  CallSetup* setup);

// "<1..8 digits><H|M|S|m|u|n>" (PROTOCOL-HTTP2.md) -> a duration.
std::optional<std::chrono::nanoseconds> ParseGrpcTimeout(std::string_view text);

}  // namespace asbuilt::gateway
