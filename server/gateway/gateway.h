// The HTTP gateway of asbuiltd: REST/JSON (protobuf's JSON mapping, routes
// from the protos' "REST:" comments) and gRPC-web (binary and text, unary
// and server-streaming) for browsers with no Envoy in front, both forwarded
// over a grpc::Channel to the real gRPC services, so every client takes the
// same code path. Also /healthz (from HealthService.Check), /metrics (the
// daemon's text plus the gateway's own series), CORS, and a static folder
// (the dashboard). docs/gateway.md describes the routes and limits.
//
// This header is light on purpose (no httplib, no generated protos): the
// daemon includes it.
#pragma once

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/common/error.h"

namespace grpc {
class Channel;
}

namespace asbuilt::gateway {

struct GatewayOptions {
  std::string host = "127.0.0.1";
  int port = 8080;                        // 0: an ephemeral port (see Gateway::port())
  std::shared_ptr<grpc::Channel> channel;  // required: where calls go (the daemon's in-process channel)
  std::filesystem::path static_dir;       // empty: no static files; else an existing folder
  std::vector<std::string> cors_origins;  // e.g. "https://dash.example.com"; "*" = any origin
  std::function<std::string()> metrics;   // Prometheus text of the rest of the server; may be empty
  std::string tls_cert;                   // PEM file paths: both set = HTTPS, both empty = HTTP
  std::string tls_key;

  // Limits, so a slow or malicious client cannot exhaust memory or threads.
  size_t max_body_bytes = size_t{8} << 20;   // request bodies (413 beyond); the gRPC message limit
  size_t max_header_bytes = size_t{64} << 10;  // all request headers together (431 beyond)
  int threads = 64;                          // connections served at once (each open stream holds one)
  int max_queued_connections = 256;          // accepted, waiting for a thread; then the accept loop waits
  std::chrono::seconds read_timeout{15};     // per socket read (a stalled upload body gives up)
  std::chrono::seconds write_timeout{30};    // per socket write (a client that stops reading)
  std::chrono::seconds keep_alive_timeout{5};
  int keep_alive_max_requests = 100;         // per connection, then it is closed
  std::chrono::seconds unary_deadline{120};  // for unary calls without a grpc-timeout header
};

class Gateway {
 public:
  // Binds and starts serving; returns once the listening socket accepts.
  // kInvalidArgument for bad options (no channel, only one of cert/key,
  // port out of range, a certificate that does not load), kNotFound for a
  // static_dir that is not a folder, kFailedPrecondition naming host:port
  // when the address cannot be bound (in use, not local).
  static Result<std::unique_ptr<Gateway>> Start(GatewayOptions options);

  ~Gateway();  // Stop()
  Gateway(const Gateway&) = delete;
  Gateway& operator=(const Gateway&) = delete;

  int port() const;  // the bound port (the ephemeral one for port 0)
  const std::string& host() const;
  bool tls() const;

  // Stops accepting, cancels the calls in flight (streams end at once),
  // lets the threads finish their connections, and returns. Idempotent.
  void Stop();

 private:
  struct Impl;
  explicit Gateway(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace asbuilt::gateway
