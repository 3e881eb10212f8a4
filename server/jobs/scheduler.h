// The job scheduler: `concurrent_jobs` worker threads that claim queued jobs
// from the metadata store (which decides priority, FIFO order and
// dependencies, so a later multi-worker store keeps the same rules), run the
// handler registered for the job's type, and record the outcome:
//   handler Ok                              -> succeeded
//   handler error                           -> failed, with its code and reason
//   kCancelled after the job's cancel       -> cancelled
//   kCancelled because the scheduler stops  -> queued again (re-run on Start)
//   unknown type / exception in the handler -> failed; the worker lives on
// Start() first re-queues jobs a dead server left running (crash recovery).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/common/error.h"
#include "server/jobs/job_handler.h"
#include "server/storage/blob_store.h"
#include "server/storage/metadata_store.h"

namespace asbuilt::jobs {

struct SchedulerOptions {
  int concurrent_jobs = 2;   // worker threads, 1..256
  int threads_per_job = 1;   // passed to handlers (JobContext::threads), 1..1024
  std::chrono::milliseconds poll_interval{1000};      // idle workers re-check the queue this often
  std::chrono::milliseconds progress_interval{250};   // at most ~4 progress writes a second per job
  int max_attempts = 3;      // interruptions (server deaths) before a job fails instead
  std::string worker_prefix = "asbuiltd";  // worker names: <prefix>-<pid>-<n>
};

struct QueueCounts {
  int64_t queued = 0;
  int64_t running = 0;
};

class Scheduler {
 public:
  Scheduler(storage::MetadataStore& store, storage::BlobStore& blobs, const HandlerRegistry& handlers,
            SchedulerOptions options = {});
  ~Scheduler();  // Stop()
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  // kInvalidArgument for absurd options, kFailedPrecondition when already
  // started; otherwise re-queues interrupted jobs and starts the workers.
  Status Start();
  // Wakes idle workers now (call after a submit) instead of at the next poll.
  void Wake();
  // Claims no more jobs, asks running ones to stop at their next progress
  // check (they are queued again unless they finish first) and joins.
  void Stop();
  bool running() const;

  // Jobs queued and running in the store (for the health service and metrics).
  Result<QueueCounts> Counts();

 private:
  void WorkerLoop(const std::string& worker);
  // Waits for Wake(), Stop() or the poll interval, whichever comes first.
  void WaitForWork(uint64_t seen_generation);
  void RunJob(storage::JobRecord job);
  Status RunHandler(JobHandler& handler, JobContext& context);
  void Finish(const storage::JobRecord& job, const Status& outcome, bool cancel_seen);
  bool stopping() const;

  storage::MetadataStore& store_;
  storage::BlobStore& blobs_;
  const HandlerRegistry& handlers_;
  SchedulerOptions options_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  uint64_t wake_generation_ = 0;
  bool stopping_ = false;
  bool started_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace asbuilt::jobs
