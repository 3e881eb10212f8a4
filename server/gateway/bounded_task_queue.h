// cpp-httplib's connection queue, bounded: a fixed number of worker threads
// (one connection each at a time) and at most `max_queued` accepted
// connections waiting for one. When the queue is full, enqueue() blocks the
// accept loop, so further clients wait in the kernel's listen backlog
// instead of costing the process memory or threads. httplib's own
// ThreadPool queues without limit.
#pragma once

#include <httplib.h>

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace asbuilt::gateway {

class BoundedTaskQueue final : public httplib::TaskQueue {
 public:
  BoundedTaskQueue(size_t threads, size_t max_queued);
  ~BoundedTaskQueue() override;

  void enqueue(std::function<void()> task) override;
  // Runs what is queued, then joins the workers (httplib calls it when the
  // listen loop ends).
  void shutdown() override;

  // Makes a blocked enqueue() return at once (the gateway is stopping; the
  // task still runs, so its socket is still closed).
  void StopWaiting();

 private:
  void Work();

  std::mutex mutex_;
  std::condition_variable work_ready_;
  std::condition_variable space_ready_;
  std::deque<std::function<void()>> tasks_;
  std::vector<std::thread> workers_;
  size_t max_queued_;
  bool shutting_down_ = false;
  bool stop_waiting_ = false;
};

}  // namespace asbuilt::gateway
