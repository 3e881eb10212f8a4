// Counts every gRPC call by method and status code, with a latency
// histogram, for /metrics. A server interceptor, so it sees calls from the
// network, the HTTP gateway and in-process clients alike.
#pragma once

#include <grpcpp/support/server_interceptor.h>

#include <array>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

namespace asbuilt::app {

class RpcMetrics {
 public:
  // Upper bounds of the latency buckets, seconds (Prometheus "le").
  static constexpr std::array<double, 10> kBuckets = {0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.5, 1.0, 5.0};

  void Record(const std::string& method, int code, double seconds);
  // Prometheus text: asbuilt_rpc_requests_total{method,code} and
  // asbuilt_rpc_duration_seconds{method} (histogram).
  std::string Text() const;
  // An interceptor factory for grpc::ServerBuilder::experimental().SetInterceptorCreators.
  std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> NewInterceptorFactory();

 private:
  struct Latency {
    std::array<uint64_t, kBuckets.size()> buckets{};
    uint64_t count = 0;
    double sum = 0.0;
  };
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, int>, uint64_t> calls_;
  std::map<std::string, Latency> latency_;
};

}  // namespace asbuilt::app
