#include "server/jobs/scheduler.h"

#include <unistd.h>

#include <exception>

#include <spdlog/spdlog.h>

namespace asbuilt::jobs {
namespace {

using storage::JobRecord;
using storage::JobState;

Status ValidateOptions(const SchedulerOptions& o) {
  if (o.concurrent_jobs < 1 || o.concurrent_jobs > 256) {
    return MakeError(ErrorCode::kInvalidArgument, "concurrent_jobs: must be 1..256, got " + std::to_string(o.concurrent_jobs));
  }
  if (o.threads_per_job < 1 || o.threads_per_job > 1024) {
    return MakeError(ErrorCode::kInvalidArgument, "threads_per_job: must be 1..1024, got " + std::to_string(o.threads_per_job));
  }
  if (o.poll_interval.count() <= 0) return MakeError(ErrorCode::kInvalidArgument, "poll_interval: must be positive");
  if (o.progress_interval.count() < 0) return MakeError(ErrorCode::kInvalidArgument, "progress_interval: must not be negative");
  if (o.max_attempts < 1) return MakeError(ErrorCode::kInvalidArgument, "max_attempts: must be at least 1");
  if (o.worker_prefix.empty() || o.worker_prefix.size() > 200) {
    return MakeError(ErrorCode::kInvalidArgument, "worker_prefix: must be 1..200 bytes");
  }
  return Status::Ok();
}

}  // namespace

Scheduler::Scheduler(storage::MetadataStore& store, storage::BlobStore& blobs, const HandlerRegistry& handlers,
                     SchedulerOptions options)
    : store_(store), blobs_(blobs), handlers_(handlers), options_(std::move(options)) {}

Scheduler::~Scheduler() { Stop(); }

Status Scheduler::Start() {
  if (auto st = ValidateOptions(options_); !st.ok()) return st;
  std::lock_guard lock(mutex_);
  if (started_) return MakeError(ErrorCode::kFailedPrecondition, "the scheduler is already started");
  auto requeued = store_.RequeueInterruptedJobs(options_.max_attempts);
  if (!requeued.ok()) return requeued.error();
  if (*requeued > 0) spdlog::warn("scheduler: {} interrupted job(s) queued again", *requeued);
  started_ = true;
  stopping_ = false;
  const std::string prefix = options_.worker_prefix + "-" + std::to_string(::getpid()) + "-";
  for (int i = 0; i < options_.concurrent_jobs; ++i) {
    workers_.emplace_back([this, name = prefix + std::to_string(i + 1)] { WorkerLoop(name); });
  }
  return Status::Ok();
}

void Scheduler::Wake() {
  {
    std::lock_guard lock(mutex_);
    ++wake_generation_;
  }
  wake_.notify_all();
}

void Scheduler::Stop() {
  {
    std::lock_guard lock(mutex_);
    if (!started_) return;
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& worker : workers_) worker.join();
  std::lock_guard lock(mutex_);
  workers_.clear();
  started_ = false;
}

bool Scheduler::running() const {
  std::lock_guard lock(mutex_);
  return started_ && !stopping_;
}

bool Scheduler::stopping() const {
  std::lock_guard lock(mutex_);
  return stopping_;
}

Result<QueueCounts> Scheduler::Counts() {
  auto counts = store_.CountJobs();
  if (!counts.ok()) return counts.error();
  QueueCounts totals;
  for (const auto& c : *counts) {
    if (c.state == JobState::kQueued) totals.queued += c.count;
    if (c.state == JobState::kRunning) totals.running += c.count;
  }
  return totals;
}

void Scheduler::WorkerLoop(const std::string& worker) {
  while (true) {
    uint64_t generation = 0;
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
      generation = wake_generation_;  // read before claiming so a Wake() during the claim is not lost
    }
    auto claimed = store_.ClaimNextJob(worker);
    if (!claimed.ok()) {
      spdlog::error("scheduler {}: claiming a job failed: {}", worker, claimed.error().ToString());
      WaitForWork(generation);
    } else if (!claimed->has_value()) {
      WaitForWork(generation);
    } else {
      RunJob(std::move(**claimed));
      Wake();  // jobs waiting on this one may be ready now
    }
  }
}

void Scheduler::WaitForWork(uint64_t seen_generation) {
  std::unique_lock lock(mutex_);
  wake_.wait_for(lock, options_.poll_interval,
                 [&] { return stopping_ || wake_generation_ != seen_generation; });
}

void Scheduler::RunJob(JobRecord job) {
  spdlog::info("job {}: running '{}' (attempt {})", job.id, job.type, job.attempts + 1);
  JobHandler* handler = handlers_.Find(job.type);
  if (handler == nullptr) {
    Finish(job, MakeError(ErrorCode::kInvalidArgument, "job type '" + job.type + "' has no handler on this server"),
           false);
    return;
  }
  // A run cut short by a crash may have stored some artifacts: this run
  // writes them again, from its inputs.
  if (job.attempts > 0) {
    auto cleared = store_.DeleteJobOutputs(job.id);
    if (!cleared.ok()) {
      Finish(job, cleared.error(), false);
      return;
    }
    if (*cleared > 0) spdlog::info("job {}: dropped {} output(s) of the interrupted run", job.id, *cleared);
  }
  JobContext context(store_, blobs_, job, options_.threads_per_job, options_.progress_interval,
                     [this] { return stopping(); });
  const Status outcome = RunHandler(*handler, context);
  Finish(job, outcome, context.cancel_requested());
}

Status Scheduler::RunHandler(JobHandler& handler, JobContext& context) {
  // A handler's exception is a bug in it; it fails that job, not the server.
  try {
    return handler.Run(context);
  } catch (const std::exception& e) {
    return MakeError(ErrorCode::kInternal, "handler '" + context.job().type + "' threw: " + e.what());
  } catch (...) {
    return MakeError(ErrorCode::kInternal, "handler '" + context.job().type + "' threw a non-standard exception");
  }
}

void Scheduler::Finish(const JobRecord& job, const Status& outcome, bool cancel_seen) {
  JobState to = JobState::kSucceeded;
  std::optional<Error> error;
  if (!outcome.ok()) {
    const bool cancelled = outcome.error().code == ErrorCode::kCancelled;
    if (cancelled && cancel_seen) {
      to = JobState::kCancelled;
      error = Error{ErrorCode::kCancelled, "cancelled by request while running"};
    } else if (cancelled && stopping()) {
      to = JobState::kQueued;  // the server is stopping: run it again on the next Start()
    } else {
      to = JobState::kFailed;
      error = outcome.error();
    }
  }
  if (to == JobState::kQueued) {
    auto note = store_.AppendJobMessage(job.id, storage::MessageLevel::kWarning,
                                        "the server stopped while this job ran; queued again to re-run from its inputs");
    if (!note.ok()) spdlog::warn("job {}: {}", job.id, note.error().ToString());
  }
  auto done = store_.TransitionJob(job.id, to, error);
  if (!done.ok()) {
    spdlog::error("job {}: recording state {} failed: {}", job.id, storage::JobStateName(to), done.error().ToString());
    return;
  }
  if (to == JobState::kFailed) {
    spdlog::warn("job {}: failed: {}", job.id, outcome.error().ToString());
  } else {
    spdlog::info("job {}: {}", job.id, storage::JobStateName(to));
  }
}

}  // namespace asbuilt::jobs
