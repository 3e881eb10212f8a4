// Progress reporting and cooperative cancellation for long-running work.
//
// Algorithms take a `const Progress&` and call Update() at natural points;
// Update() returns false once the caller asked to cancel, and the algorithm
// then returns ErrorCode::kCancelled. The callback is throttled so a tight
// loop may call Update() often without flooding a job watcher.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string_view>

namespace asbuilt {

// fraction in [0, 1] of the named stage; return false to request cancellation.
using ProgressCallback = std::function<bool(std::string_view stage, double fraction)>;

class Progress {
 public:
  Progress() = default;  // reports nowhere, never cancels
  explicit Progress(ProgressCallback callback,
                    std::chrono::milliseconds min_interval = std::chrono::milliseconds(200));

  // Thread-safe. Returns false when cancellation was requested (now or earlier).
  // Calls closer together than min_interval only check for cancellation,
  // except fraction >= 1, which is always delivered.
  bool Update(std::string_view stage, double fraction) const;
  bool cancelled() const;

  // A Progress that maps [0,1] of a sub-step into [begin,end] of this one.
  Progress Sub(double begin, double end) const;

 private:
  struct Shared;
  std::shared_ptr<Shared> shared_;
  double begin_ = 0.0;
  double end_ = 1.0;
};

}  // namespace asbuilt
