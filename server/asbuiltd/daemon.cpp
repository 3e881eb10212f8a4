#include "server/asbuiltd/daemon.h"

#include <fmt/format.h>
#include <grpcpp/grpcpp.h>
#include <signal.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "server/api/version.h"
#include "server/gateway/gateway.h"

namespace asbuilt::daemon {
namespace {

// gRPC messages are bounded so one call cannot claim the server's memory;
// upload chunks are at most 4 MiB (common.proto), which leaves headroom.
constexpr int kMaxMessageBytes = 8 << 20;
// Threads the synchronous server may use for calls in flight: enough for the
// issue's 50 clients watching jobs at once, bounded so a flood of slow
// clients gets RESOURCE_EXHAUSTED instead of exhausting the process.
constexpr int kMaxServerThreads = 256;

sigset_t ShutdownSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  return set;
}

Result<std::string> ReadPem(const std::string& path, const char* flag) {
  std::ifstream in(path);
  if (!in) return MakeError(ErrorCode::kNotFound, std::string(flag) + " " + path + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  if (text.str().find("-----BEGIN") == std::string::npos) {
    return MakeError(ErrorCode::kInvalidData, std::string(flag) + " " + path + ": not a PEM file");
  }
  return text.str();
}

Result<std::shared_ptr<grpc::ServerCredentials>> Credentials(const TlsFiles& tls) {
  if (!tls.enabled()) return grpc::InsecureServerCredentials();
  auto cert = ReadPem(tls.cert, "--tls-cert");
  if (!cert.ok()) return cert.error();
  auto key = ReadPem(tls.key, "--tls-key");
  if (!key.ok()) return key.error();
  grpc::SslServerCredentialsOptions ssl;
  ssl.pem_key_cert_pairs.push_back({*key, *cert});
  return grpc::SslServerCredentials(ssl);
}

std::unique_ptr<grpc::Server> StartGrpc(const DaemonOptions& options, app::ServiceStack& stack,
                                        std::shared_ptr<grpc::ServerCredentials> credentials, int* bound_port) {
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.listen.ToString(), std::move(credentials), bound_port);
  // Without this gRPC sets SO_REUSEPORT, and a second server on the same
  // port would silently share the traffic instead of failing to start.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.SetMaxReceiveMessageSize(kMaxMessageBytes);
  builder.SetMaxSendMessageSize(kMaxMessageBytes);
  grpc::ResourceQuota quota("asbuiltd");
  quota.SetMaxThreads(kMaxServerThreads);
  builder.SetResourceQuota(quota);
  stack.RegisterServices(builder);
  return builder.BuildAndStart();
}

Result<std::unique_ptr<gateway::Gateway>> StartGateway(const DaemonOptions& options, app::ServiceStack& stack,
                                                       grpc::Server& server) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(kMaxMessageBytes);
  args.SetMaxSendMessageSize(kMaxMessageBytes);
  gateway::GatewayOptions gw;
  gw.host = options.http->host;
  gw.port = options.http->port;
  gw.channel = server.InProcessChannel(args);
  gw.static_dir = options.static_dir;
  gw.cors_origins = options.cors_origins;
  gw.metrics = [&stack] { return stack.MetricsText(); };
  gw.tls_cert = options.tls.cert;
  gw.tls_key = options.tls.key;
  return gateway::Gateway::Start(std::move(gw));
}

int WaitForShutdownSignal() {
  const sigset_t signals = ShutdownSignals();
  int signal_number = 0;
  while (sigwait(&signals, &signal_number) != 0) {
  }
  return signal_number;
}

}  // namespace

void BlockShutdownSignals() {
  const sigset_t signals = ShutdownSignals();
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
}

bool NeedsTokens(const DaemonOptions& options) {
  return !options.listen.IsLoopback() || (options.http && !options.http->IsLoopback());
}

int RunDaemon(const DaemonOptions& options, app::ServiceStack& stack) {
  auto credentials = Credentials(options.tls);
  if (!credentials.ok()) {
    spdlog::error("{}", credentials.error().message);
    return kExitFailure;
  }
  if (Status started = stack.Start(); !started.ok()) {
    spdlog::error("starting the job scheduler: {}", started.error().ToString());
    return kExitFailure;
  }
  int bound_port = 0;
  std::unique_ptr<grpc::Server> server = StartGrpc(options, stack, *credentials, &bound_port);
  if (server == nullptr || bound_port == 0) {
    spdlog::error("cannot listen on {}: the address is in use or not available on this machine",
                  options.listen.ToString());
    return kExitFailure;
  }
  std::unique_ptr<gateway::Gateway> http;
  if (options.http) {
    auto gw = StartGateway(options, stack, *server);
    if (!gw.ok()) {
      spdlog::error("HTTP gateway: {}", gw.error().message);
      server->Shutdown();
      return kExitFailure;
    }
    http = std::move(*gw);
  }
  const std::string address = options.listen.WithPort(bound_port);
  spdlog::info("asbuiltd {} serving gRPC on {}{} (data {}, {} job(s) at once){}{}", api::ServerVersion(), address,
               options.tls.enabled() ? " with TLS" : "", stack.data_dir().string(), stack.options().jobs,
               stack.options().require_token ? "; API tokens required" : "",
               NeedsTokens(options) ? "; reachable beyond this machine" : "");
  // stdout carries only these lines: scripts and tests read the ports.
  fmt::print(stdout, "listening on {}\n", address);
  if (http) {
    const std::string http_address = options.http->WithPort(http->port());
    spdlog::info("HTTP gateway on {}://{} (REST /v1/..., gRPC-web, /healthz, /metrics{})", http->tls() ? "https" : "http",
                 http_address, options.static_dir.empty() ? "" : ", dashboard at /");
    fmt::print(stdout, "http listening on {}\n", http_address);
  }
  std::fflush(stdout);

  const int signal_number = WaitForShutdownSignal();
  spdlog::info("{}: shutting down (calls in flight get {} s)", strsignal(signal_number), options.shutdown_grace.count());
  stack.SetServing(false);  // health says NOT_SERVING, watches end
  if (http) http->Stop();
  server->Shutdown(std::chrono::system_clock::now() + options.shutdown_grace);
  server->Wait();
  stack.Stop();  // running jobs stop at their next progress check and are re-queued
  spdlog::info("stopped");
  return kExitOk;
}

}  // namespace asbuilt::daemon
