#include "core/common/progress.h"

#include <algorithm>
#include <atomic>
#include <mutex>

namespace asbuilt {

struct Progress::Shared {
  ProgressCallback callback;
  std::chrono::milliseconds min_interval;
  std::mutex mutex;
  std::chrono::steady_clock::time_point last{};
  std::atomic<bool> cancelled{false};
};

Progress::Progress(ProgressCallback callback, std::chrono::milliseconds min_interval)
    : shared_(std::make_shared<Shared>()) {
  shared_->callback = std::move(callback);
  shared_->min_interval = min_interval;
}

bool Progress::cancelled() const {
  return shared_ && shared_->cancelled.load(std::memory_order_relaxed);
}

bool Progress::Update(std::string_view stage, double fraction) const {
  if (!shared_ || !shared_->callback) return true;
  if (shared_->cancelled.load(std::memory_order_relaxed)) return false;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const double mapped = begin_ + (end_ - begin_) * fraction;
  const auto now = std::chrono::steady_clock::now();
  std::unique_lock lock(shared_->mutex, std::try_to_lock);
  if (!lock.owns_lock()) return true;  // another thread is reporting right now
  if (fraction < 1.0 && shared_->last != std::chrono::steady_clock::time_point{} &&
      now - shared_->last < shared_->min_interval) {
    return true;
  }
  shared_->last = now;
  if (!shared_->callback(stage, mapped)) {
    shared_->cancelled.store(true, std::memory_order_relaxed);
    return false;
  }
  return true;
}

Progress Progress::Sub(double begin, double end) const {
  Progress sub = *this;
  sub.begin_ = begin_ + (end_ - begin_) * begin;
  sub.end_ = begin_ + (end_ - begin_) * end;
  return sub;
}

}  // namespace asbuilt
