#include "server/gateway/bounded_task_queue.h"

#include <algorithm>

namespace asbuilt::gateway {

BoundedTaskQueue::BoundedTaskQueue(size_t threads, size_t max_queued) : max_queued_(std::max<size_t>(1, max_queued)) {
  threads = std::max<size_t>(1, threads);
  workers_.reserve(threads);
  for (size_t i = 0; i < threads; ++i) workers_.emplace_back([this] { Work(); });
}

BoundedTaskQueue::~BoundedTaskQueue() { shutdown(); }

void BoundedTaskQueue::enqueue(std::function<void()> task) {
  std::unique_lock<std::mutex> lock(mutex_);
  space_ready_.wait(lock, [this] { return tasks_.size() < max_queued_ || stop_waiting_ || shutting_down_; });
  tasks_.push_back(std::move(task));
  work_ready_.notify_one();
}

void BoundedTaskQueue::StopWaiting() {
  std::lock_guard<std::mutex> lock(mutex_);
  stop_waiting_ = true;
  space_ready_.notify_all();
}

void BoundedTaskQueue::shutdown() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (shutting_down_ && workers_.empty()) return;
    shutting_down_ = true;
  }
  work_ready_.notify_all();
  space_ready_.notify_all();
  for (std::thread& worker : workers_) {
    if (worker.joinable()) worker.join();
  }
  workers_.clear();
}

void BoundedTaskQueue::Work() {
  while (true) {
    std::function<void()> task;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_ready_.wait(lock, [this] { return !tasks_.empty() || shutting_down_; });
      if (tasks_.empty()) return;  // shutting down with nothing left
      task = std::move(tasks_.front());
      tasks_.pop_front();
      space_ready_.notify_one();
    }
    task();
  }
}

}  // namespace asbuilt::gateway
