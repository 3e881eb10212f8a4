// What a job type plugs into the scheduler: a JobHandler that runs one job
// through a JobContext, and the HandlerRegistry mapping type names to handlers.
//
// The context is the handler's only way to the outside: it reads the job's
// parameters and inputs from the record, reports progress (written to the
// store, throttled; Update() returns false once a cancel was requested or the
// server is stopping), adds messages, and writes artifacts. An artifact's
// blob is stored completely (temp file, fsync, rename) before the artifact is
// recorded, so a listed artifact always has all its bytes.
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "server/storage/blob_store.h"
#include "server/storage/metadata_store.h"

namespace asbuilt::jobs {

class JobContext {
 public:
  // `stopping` says whether the scheduler is shutting down (the job should
  // stop at its next progress check and will be queued again).
  JobContext(storage::MetadataStore& store, storage::BlobStore& blobs, storage::JobRecord job, int threads,
             std::chrono::milliseconds progress_interval, std::function<bool()> stopping);
  JobContext(const JobContext&) = delete;
  JobContext& operator=(const JobContext&) = delete;

  const storage::JobRecord& job() const { return job_; }
  // Call Update(stage, fraction) in long loops; false => return kCancelled.
  const Progress& progress() const { return progress_; }
  // How many threads the job may use (SchedulerOptions::threads_per_job).
  int threads() const { return threads_; }
  // For reading input datasets' blobs.
  storage::BlobStore& blobs() { return blobs_; }
  storage::MetadataStore& store() { return store_; }

  Status AddMessage(storage::MessageLevel level, std::string_view text);
  // Stores the bytes as a blob, then records the artifact (name unique per job).
  Result<storage::ArtifactRecord> WriteArtifact(std::string_view name, std::string_view media_type,
                                                std::string_view bytes);
  // Same for a file the handler wrote (copied in; the file is left as it is).
  Result<storage::ArtifactRecord> WriteArtifactFile(std::string_view name, std::string_view media_type,
                                                    const std::filesystem::path& file);

  // True once the progress callback saw a cancel request for this job (as
  // opposed to a scheduler shutdown).
  bool cancel_requested() const { return cancel_seen_->load(); }

 private:
  Status CheckArtifactFields(std::string_view name, std::string_view media_type) const;
  Result<storage::ArtifactRecord> Record(std::string_view name, std::string_view media_type,
                                         const storage::BlobInfo& blob);

  storage::MetadataStore& store_;
  storage::BlobStore& blobs_;
  storage::JobRecord job_;
  int threads_;
  std::shared_ptr<std::atomic<bool>> cancel_seen_;  // shared with the progress callback
  Progress progress_;
};

class JobHandler {
 public:
  virtual ~JobHandler() = default;
  // The job type it runs ([a-z0-9_], 1..64), e.g. "reconstruct".
  virtual std::string_view type() const = 0;
  // Runs one job. Called from several worker threads at once for different
  // jobs, so a handler keeps no per-job state in itself. Returns the error
  // the job fails with; kCancelled after Progress::Update returned false.
  virtual Status Run(JobContext& context) = 0;
};

class HandlerRegistry {
 public:
  // kInvalidArgument for a malformed type name, kAlreadyExists for a taken one.
  Status Register(std::unique_ptr<JobHandler> handler);
  // nullptr when no handler runs `type`.
  JobHandler* Find(std::string_view type) const;
  std::vector<std::string> Types() const;

 private:
  std::map<std::string, std::unique_ptr<JobHandler>, std::less<>> handlers_;
};

}  // namespace asbuilt::jobs
