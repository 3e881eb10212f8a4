#include "server/app/rpc_metrics.h"

#include <fmt/format.h>
#include <grpcpp/grpcpp.h>

#include <chrono>

namespace asbuilt::app {
namespace {

using grpc::experimental::InterceptionHookPoints;

std::string CodeName(int code) {
  static constexpr std::array<const char*, 17> kNames = {
      "OK",        "CANCELLED",         "UNKNOWN",        "INVALID_ARGUMENT", "DEADLINE_EXCEEDED", "NOT_FOUND",
      "ALREADY_EXISTS", "PERMISSION_DENIED", "RESOURCE_EXHAUSTED", "FAILED_PRECONDITION", "ABORTED", "OUT_OF_RANGE",
      "UNIMPLEMENTED", "INTERNAL", "UNAVAILABLE", "DATA_LOSS", "UNAUTHENTICATED"};
  return code >= 0 && code < static_cast<int>(kNames.size()) ? kNames[static_cast<size_t>(code)]
                                                             : std::to_string(code);
}

class MetricsInterceptor final : public grpc::experimental::Interceptor {
 public:
  MetricsInterceptor(RpcMetrics* metrics, std::string method)
      : metrics_(metrics), method_(std::move(method)), start_(std::chrono::steady_clock::now()) {}

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS)) {
      const grpc::Status status = methods->GetSendStatus();
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      metrics_->Record(method_, status.error_code(), seconds);
    }
    methods->Proceed();
  }

 private:
  RpcMetrics* metrics_;
  std::string method_;
  std::chrono::steady_clock::time_point start_;
};

class MetricsInterceptorFactory final : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  explicit MetricsInterceptorFactory(RpcMetrics* metrics) : metrics_(metrics) {}
  grpc::experimental::Interceptor* CreateServerInterceptor(grpc::experimental::ServerRpcInfo* info) override {
    return new MetricsInterceptor(metrics_, info->method() != nullptr ? info->method() : "unknown");
  }

 private:
  RpcMetrics* metrics_;
};

}  // namespace

void RpcMetrics::Record(const std::string& method, int code, double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++calls_[{method, code}];
  Latency& latency = latency_[method];
  for (size_t i = 0; i < kBuckets.size(); ++i) {
    if (seconds <= kBuckets[i]) ++latency.buckets[i];
  }
  ++latency.count;
  latency.sum += seconds;
}

std::string RpcMetrics::Text() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string out;
  out += "# HELP asbuilt_rpc_requests_total gRPC calls finished, by method and status code.\n";
  out += "# TYPE asbuilt_rpc_requests_total counter\n";
  for (const auto& [key, count] : calls_) {
    out += fmt::format("asbuilt_rpc_requests_total{{method=\"{}\",code=\"{}\"}} {}\n", key.first, CodeName(key.second),
                       count);
  }
  out += "# HELP asbuilt_rpc_duration_seconds Time from a call's start to its status, by method.\n";
  out += "# TYPE asbuilt_rpc_duration_seconds histogram\n";
  for (const auto& [method, latency] : latency_) {
    for (size_t i = 0; i < kBuckets.size(); ++i) {
      out += fmt::format("asbuilt_rpc_duration_seconds_bucket{{method=\"{}\",le=\"{}\"}} {}\n", method, kBuckets[i],
                         latency.buckets[i]);
    }
    out += fmt::format("asbuilt_rpc_duration_seconds_bucket{{method=\"{}\",le=\"+Inf\"}} {}\n", method, latency.count);
    out += fmt::format("asbuilt_rpc_duration_seconds_sum{{method=\"{}\"}} {:.6f}\n", method, latency.sum);
    out += fmt::format("asbuilt_rpc_duration_seconds_count{{method=\"{}\"}} {}\n", method, latency.count);
  }
  return out;
}

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> RpcMetrics::NewInterceptorFactory() {
  return std::make_unique<MetricsInterceptorFactory>(this);
}

}  // namespace asbuilt::app
