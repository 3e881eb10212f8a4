// A bound on long-lived server streams (WatchJob, downloads): each holds one
// of the synchronous server's threads for as long as it lasts, so without a
// bound enough slow clients could starve every other call. Past the bound a
// new stream is RESOURCE_EXHAUSTED at once.
#pragma once

#include <atomic>
#include <optional>

namespace asbuilt::services {

class StreamSlots {
 public:
  explicit StreamSlots(int capacity) : capacity_(capacity) {}

  class Slot {
   public:
    explicit Slot(StreamSlots* owner) : owner_(owner) {}
    Slot(Slot&& other) noexcept : owner_(other.owner_) { other.owner_ = nullptr; }
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;
    Slot& operator=(Slot&&) = delete;
    ~Slot() {
      if (owner_ != nullptr) owner_->in_use_.fetch_sub(1);
    }

   private:
    StreamSlots* owner_;
  };

  // nullopt when all slots are taken.
  std::optional<Slot> TryAcquire() {
    if (in_use_.fetch_add(1) >= capacity_) {
      in_use_.fetch_sub(1);
      return std::nullopt;
    }
    return std::optional<Slot>(std::in_place, this);
  }
  int in_use() const { return in_use_.load(); }
  int capacity() const { return capacity_; }

 private:
  const int capacity_;
  std::atomic<int> in_use_{0};
};

}  // namespace asbuilt::services
