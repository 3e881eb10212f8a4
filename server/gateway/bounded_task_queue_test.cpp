#include "server/gateway/bounded_task_queue.h"

#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <thread>

namespace asbuilt::gateway {
namespace {

TEST(BoundedTaskQueue, EnqueueWaitsForSpaceAndEveryTaskRuns) {
  BoundedTaskQueue queue(/*threads=*/1, /*max_queued=*/1);
  std::promise<void> release;
  std::shared_future<void> gate = release.get_future().share();
  std::promise<void> first_started;
  std::atomic<int> ran{0};
  queue.enqueue([&] {
    first_started.set_value();
    gate.wait();
    ++ran;
  });
  first_started.get_future().wait();  // the only worker is busy
  queue.enqueue([&] { ++ran; });      // the one queue slot
  std::atomic<bool> third_returned{false};
  std::thread producer([&] {
    queue.enqueue([&] { ++ran; });
    third_returned = true;
  });
  // While the worker is held and the slot taken, the third enqueue cannot
  // have returned, however long we look.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(third_returned.load());
  release.set_value();
  producer.join();
  EXPECT_TRUE(third_returned.load());
  queue.shutdown();
  EXPECT_EQ(ran.load(), 3);
}

TEST(BoundedTaskQueue, StopWaitingReleasesABlockedEnqueueAndShutdownRunsIt) {
  BoundedTaskQueue queue(1, 1);
  std::promise<void> release;
  std::shared_future<void> gate = release.get_future().share();
  std::promise<void> started;
  std::atomic<int> ran{0};
  queue.enqueue([&] {
    started.set_value();
    gate.wait();
    ++ran;
  });
  started.get_future().wait();
  queue.enqueue([&] { ++ran; });
  std::thread producer([&] { queue.enqueue([&] { ++ran; }); });
  queue.StopWaiting();  // the gateway is stopping: the accept loop must not stay blocked
  producer.join();
  release.set_value();
  queue.shutdown();
  queue.shutdown();  // idempotent
  EXPECT_EQ(ran.load(), 3);  // nothing queued is dropped (each task closes its socket)
}

}  // namespace
}  // namespace asbuilt::gateway
