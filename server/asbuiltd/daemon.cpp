#include "server/asbuiltd/daemon.h"

#include <fmt/format.h>
#include <grpcpp/grpcpp.h>
#include <signal.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <thread>

#include "server/api/health_service.h"
#include "server/api/version.h"
#include "server/jobs/scheduler.h"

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

int EffectiveThreadsPerJob(const DaemonOptions& options) {
  if (options.threads_per_job > 0) return options.threads_per_job;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, cores / std::max(1, options.jobs));
}

std::unique_ptr<grpc::Server> StartServer(const DaemonOptions& options, api::HealthService& health,
                                          int* bound_port) {
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.listen.ToString(), grpc::InsecureServerCredentials(), bound_port);
  // Without this gRPC sets SO_REUSEPORT, and a second server on the same
  // port would silently share the traffic instead of failing to start.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.SetMaxReceiveMessageSize(kMaxMessageBytes);
  builder.SetMaxSendMessageSize(kMaxMessageBytes);
  grpc::ResourceQuota quota("asbuiltd");
  quota.SetMaxThreads(kMaxServerThreads);
  builder.SetResourceQuota(quota);
  builder.RegisterService(&health);
  return builder.BuildAndStart();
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

int RunDaemon(const DaemonOptions& options, DaemonStorage storage) {
  // Job types register here as their issues land (fit_pipes, measure, ...);
  // until then a submitted job fails with "no handler on this server".
  jobs::HandlerRegistry handlers;
  jobs::SchedulerOptions scheduling;
  scheduling.concurrent_jobs = options.jobs;
  scheduling.threads_per_job = EffectiveThreadsPerJob(options);
  jobs::Scheduler scheduler(storage.store, storage.blobs, handlers, scheduling);
  if (Status started = scheduler.Start(); !started.ok()) {
    spdlog::error("job scheduler: {}", started.error().ToString());
    return kExitFailure;
  }
  api::HealthService health(std::string(api::ServerVersion()), [&scheduler] {
    api::QueueCounts counts;
    if (auto c = scheduler.Counts(); c.ok()) {
      counts.queued = static_cast<uint32_t>(c->queued);
      counts.running = static_cast<uint32_t>(c->running);
    }
    return counts;
  });

  int bound_port = 0;
  std::unique_ptr<grpc::Server> server = StartServer(options, health, &bound_port);
  if (server == nullptr || bound_port == 0) {
    spdlog::error("cannot listen on {}: the address is in use or not available on this machine",
                  options.listen.ToString());
    return kExitFailure;
  }
  const std::string address = options.listen.WithPort(bound_port);
  spdlog::info("asbuiltd {} serving on {} (data {}, {} job(s) at once, {} thread(s) each){}",
               api::ServerVersion(), address, options.data_dir.string(), options.jobs,
               EffectiveThreadsPerJob(options),
               options.listen.IsLoopback() ? "" : "; reachable beyond this machine");
  // The one line on stdout: scripts and tests read the bound port from it.
  fmt::print(stdout, "listening on {}\n", address);
  std::fflush(stdout);

  const int signal_number = WaitForShutdownSignal();
  spdlog::info("{}: shutting down (calls in flight get {} s)", strsignal(signal_number),
               options.shutdown_grace.count());
  health.SetServing(false);
  server->Shutdown(std::chrono::system_clock::now() + options.shutdown_grace);
  server->Wait();
  scheduler.Stop();  // running jobs stop at their next progress check and are re-queued
  spdlog::info("stopped");
  return kExitOk;
}

}  // namespace asbuilt::daemon
