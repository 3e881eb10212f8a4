// Cross-origin access for browsers (the dashboard served from elsewhere, a
// grpc-web client on another port). Default: no origin beyond the
// gateway's own (the browser needs no CORS headers for same-origin calls).
// "*" allows any origin; the origin is echoed back (with Vary: Origin), not
// "*", and credentials (cookies) are never allowed: the API authenticates
// with a bearer token in the authorization header.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace asbuilt::gateway {

struct CorsHeaders {
  std::vector<std::pair<std::string, std::string>> headers;
};

class CorsPolicy {
 public:
  explicit CorsPolicy(std::vector<std::string> allowed_origins);

  bool Allows(std::string_view origin) const;

  // Headers for an actual request from `origin` (empty when not allowed or
  // when there is no Origin header).
  CorsHeaders ForRequest(std::string_view origin) const;
  // Headers for a preflight (OPTIONS with Access-Control-Request-Method);
  // empty when the origin is not allowed.
  CorsHeaders ForPreflight(std::string_view origin) const;

 private:
  std::vector<std::string> allowed_origins_;
  bool any_origin_ = false;
};

}  // namespace asbuilt::gateway
