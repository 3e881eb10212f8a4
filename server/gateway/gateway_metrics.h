// The gateway's own Prometheus series, appended to the daemon's /metrics:
//   asbuilt_http_requests_total{route="GET /v1/jobs/{id}",code="200"}
//   asbuilt_http_requests_in_flight
// Routes are templates or fixed classes ("static", "unmatched"), never raw
// paths, so a client cannot grow the series without bound.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>

namespace asbuilt::gateway {

class GatewayMetrics {
 public:
  void RequestStarted();
  void RequestFinished();
  void Count(const std::string& route, int http_status);

  int64_t in_flight() const { return in_flight_.load(); }
  uint64_t count(const std::string& route, int http_status) const;

  // Prometheus text exposition format 0.0.4.
  std::string Text() const;

 private:
  std::atomic<int64_t> in_flight_{0};
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, int>, uint64_t> requests_;
};

}  // namespace asbuilt::gateway
