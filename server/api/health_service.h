// asbuilt.v1.HealthService: is the server serving, its version, uptime and
// how many jobs wait or run. Needs no token (load balancers probe it).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include "asbuilt/v1/health.grpc.pb.h"

namespace asbuilt::api {

struct QueueCounts {
  uint32_t queued = 0;   // jobs waiting for a worker or a dependency
  uint32_t running = 0;
};

// Clocks are injectable so tests can check the uptime exactly.
struct HealthClocks {
  std::function<std::chrono::system_clock::time_point()> wall = [] {
    return std::chrono::system_clock::now();
  };
  std::function<std::chrono::steady_clock::time_point()> steady = [] {
    return std::chrono::steady_clock::now();
  };
};

class HealthService final : public v1::HealthService::Service {
 public:
  using QueueCountsFn = std::function<QueueCounts()>;
  // `queue_counts` is called on every Check (from gRPC's threads): it must be
  // thread-safe and cheap. The start time is taken now.
  HealthService(std::string version, QueueCountsFn queue_counts,
                HealthClocks clocks = HealthClocks());

  // NOT_SERVING while shutting down, so probes stop sending work here.
  void SetServing(bool serving) { serving_.store(serving); }

  grpc::Status Check(grpc::ServerContext* context, const v1::HealthCheckRequest* request,
                     v1::HealthCheckResponse* response) override;

 private:
  std::string version_;
  QueueCountsFn queue_counts_;
  HealthClocks clocks_;
  std::chrono::system_clock::time_point start_wall_;
  std::chrono::steady_clock::time_point start_steady_;  // uptime never jumps with the wall clock
  std::atomic<bool> serving_{true};
};

}  // namespace asbuilt::api
