#include "server/gateway/cors_policy.h"

#include <algorithm>

namespace asbuilt::gateway {
namespace {

// What a grpc-web or REST client in a browser sends (grpc-web adds
// x-grpc-web, x-user-agent and grpc-timeout).
constexpr std::string_view kAllowedHeaders =
    "authorization, content-type, x-grpc-web, x-user-agent, grpc-timeout, accept";
// What a script may read: the gRPC status of a grpc-web call (trailers-only
// responses carry it in headers) and the download metadata.
constexpr std::string_view kExposedHeaders =
    "grpc-status, grpc-message, content-length, content-disposition, asbuilt-upload-id";
constexpr std::string_view kAllowedMethods = "GET, HEAD, POST, PUT, DELETE, OPTIONS";
constexpr std::string_view kPreflightMaxAgeSeconds = "600";

}  // namespace

CorsPolicy::CorsPolicy(std::vector<std::string> allowed_origins) : allowed_origins_(std::move(allowed_origins)) {
  any_origin_ = std::find(allowed_origins_.begin(), allowed_origins_.end(), "*") != allowed_origins_.end();
}

bool CorsPolicy::Allows(std::string_view origin) const {
  if (origin.empty()) return false;
  if (any_origin_) return true;
  return std::find(allowed_origins_.begin(), allowed_origins_.end(), origin) != allowed_origins_.end();
}

CorsHeaders CorsPolicy::ForRequest(std::string_view origin) const {
  CorsHeaders result;
  if (!Allows(origin)) return result;
  result.headers = {{"Access-Control-Allow-Origin", std::string(origin)},
                    {"Vary", "Origin"},
                    {"Access-Control-Expose-Headers", std::string(kExposedHeaders)}};
  return result;
}

CorsHeaders CorsPolicy::ForPreflight(std::string_view origin) const {
  CorsHeaders result;
  if (!Allows(origin)) return result;
  result.headers = {{"Access-Control-Allow-Origin", std::string(origin)},
                    {"Vary", "Origin"},
                    {"Access-Control-Allow-Methods", std::string(kAllowedMethods)},
                    {"Access-Control-Allow-Headers", std::string(kAllowedHeaders)},
                    {"Access-Control-Expose-Headers", std::string(kExposedHeaders)},
                    {"Access-Control-Max-Age", std::string(kPreflightMaxAgeSeconds)}};
  return result;
}

}  // namespace asbuilt::gateway
