#include "server/gateway/gateway_metrics.h"

namespace asbuilt::gateway {
namespace {

// Label values escape backslash, double quote and newline.
std::string EscapeLabel(const std::string& value) {
  std::string escaped;
  escaped.reserve(value.size());
  for (char c : value) {
    if (c == '\\' || c == '"') {
      escaped.push_back('\\');
      escaped.push_back(c);
    } else if (c == '\n') {
      escaped += "\\n";
    } else {
      escaped.push_back(c);
    }
  }
  return escaped;
}

}  // namespace

void GatewayMetrics::RequestStarted() { in_flight_.fetch_add(1); }

void GatewayMetrics::RequestFinished() { in_flight_.fetch_sub(1); }

void GatewayMetrics::Count(const std::string& route, int http_status) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++requests_[{route, http_status}];
}

uint64_t GatewayMetrics::count(const std::string& route, int http_status) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = requests_.find({route, http_status});
  return it == requests_.end() ? 0 : it->second;
}

std::string GatewayMetrics::Text() const {
  std::string text;
  text += "# HELP asbuilt_http_requests_total HTTP requests the gateway answered, by route and status code.\n";
  text += "# TYPE asbuilt_http_requests_total counter\n";
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [key, value] : requests_) {
      text += "asbuilt_http_requests_total{route=\"" + EscapeLabel(key.first) + "\",code=\"" +
              std::to_string(key.second) + "\"} " + std::to_string(value) + "\n";
    }
  }
  text += "# HELP asbuilt_http_requests_in_flight HTTP requests being answered now (streams included).\n";
  text += "# TYPE asbuilt_http_requests_in_flight gauge\n";
  text += "asbuilt_http_requests_in_flight " + std::to_string(in_flight_.load()) + "\n";
  return text;
}

}  // namespace asbuilt::gateway
