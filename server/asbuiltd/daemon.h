// The server process: serves the gRPC API and the HTTP gateway (REST/JSON,
// gRPC-web, /healthz, /metrics, the dashboard folder) until SIGTERM or
// SIGINT, then stops accepting calls, lets the ones in flight finish
// (bounded), re-queues running jobs and returns.
#pragma once

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "server/api/listen_address.h"
#include "server/app/service_stack.h"

namespace asbuilt::daemon {

struct TlsFiles {
  std::string cert;  // PEM certificate chain
  std::string key;   // PEM private key
  bool enabled() const { return !cert.empty(); }
};

struct DaemonOptions {
  api::ListenAddress listen;                 // gRPC; port 0: an ephemeral port
  std::optional<api::ListenAddress> http;    // the HTTP gateway; nullopt = off
  std::filesystem::path static_dir;          // served by the gateway at /; empty = none
  std::vector<std::string> cors_origins;     // browser origins allowed to call the gateway
  TlsFiles tls;                              // for both gRPC and HTTP when given
  std::chrono::seconds shutdown_grace{10};   // in-flight calls get this long after a signal
};

// Exit codes of asbuiltd.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  // could not start (address in use, data directory) or failed
inline constexpr int kExitUsage = 2;    // bad flags

// Blocks SIGTERM and SIGINT for the whole process (call before any thread
// starts, so every thread inherits the mask and the signals reach sigwait).
void BlockShutdownSignals();

// Whether a server on these addresses must require API tokens: whenever
// either one is reachable beyond loopback.
bool NeedsTokens(const DaemonOptions& options);

// Starts the stack (re-queues jobs a dead server left running, repairs
// uploads), serves until a shutdown signal and prints "listening on
// HOST:PORT" (the gRPC port actually bound), then "http listening on
// HOST:PORT" when the gateway runs, on stdout once calls are accepted.
// Returns an exit code.
int RunDaemon(const DaemonOptions& options, app::ServiceStack& stack);

}  // namespace asbuilt::daemon
