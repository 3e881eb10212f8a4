// Views prepared ahead of the first open: when a point-cloud dataset is
// registered (an upload completed, a job registered an output cloud), its
// view is built in the background and stored in the ViewCache, so the
// dashboard's first open of a 20M-point cloud reads tiles instead of waiting
// ~20 s for the octree. One worker thread, datasets in arrival order; the
// cache runs one build at a time, so a view request that arrives during a
// background build of the same file waits for it and reuses it (no second
// build). Enqueue never blocks: it is called from the upload RPC.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "server/storage/metadata_store.h"
#include "server/views/view_cache.h"

namespace asbuilt::views {

class ViewPrebuilder {
 public:
  explicit ViewPrebuilder(ViewCache& cache);
  ~ViewPrebuilder();  // Stop()
  ViewPrebuilder(const ViewPrebuilder&) = delete;
  ViewPrebuilder& operator=(const ViewPrebuilder&) = delete;

  // Queues the dataset's view when it is a point cloud of one file whose
  // view is not queued yet; anything else is ignored. Never blocks.
  void Enqueue(const storage::DatasetRecord& dataset);
  // Waits until the queue is empty and no build runs (tests, shutdown logs).
  void WaitIdle();
  // Cancels the running build at its next progress check (nothing is cached
  // from it), drops the queue and joins the worker. Enqueue is ignored after.
  void Stop();

  int64_t built() const;   // views this prebuilder built
  int64_t failed() const;  // builds that ended in an error (a cloud the reader refuses, ...)

 private:
  struct Item {
    storage::DatasetFile file;
    std::string what;
  };
  void WorkerLoop();
  void Prepare(const Item& item);

  ViewCache& cache_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  std::deque<Item> queue_;
  std::set<std::string> pending_;  // file sha256s queued or building
  bool busy_ = false;
  bool stopping_ = false;
  int64_t built_ = 0;
  int64_t failed_ = 0;
  std::thread worker_;
};

}  // namespace asbuilt::views
