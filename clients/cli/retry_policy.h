// Which failures are worth retrying, and how long to wait: the server
// restarting or the network dropping (UNAVAILABLE) is retried with
// exponential backoff; anything else is the server's final answer.
#pragma once

#include <grpcpp/support/status.h>

#include <chrono>

namespace asbuilt::cli {

inline constexpr int kMaxTransientRetries = 6;  // 0.5 + 1 + 2 + 4 + 8 + 8 s: outlasts a server restart

bool IsTransient(const grpc::Status& status);
// 500 ms doubled per attempt (attempt 0 first), at most 8 s.
std::chrono::milliseconds BackoffDelay(int attempt);

}  // namespace asbuilt::cli
