#include "clients/cli/retry_policy.h"

#include <algorithm>

namespace asbuilt::cli {

bool IsTransient(const grpc::Status& status) { return status.error_code() == grpc::StatusCode::UNAVAILABLE; }

std::chrono::milliseconds BackoffDelay(int attempt) {
  constexpr int64_t kFirstMs = 500;
  constexpr int64_t kMaxMs = 8000;
  const int shift = std::clamp(attempt, 0, 16);
  return std::chrono::milliseconds(std::min(kMaxMs, kFirstMs << shift));
}

}  // namespace asbuilt::cli
