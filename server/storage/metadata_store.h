// What the server remembers: datasets, uploads, jobs with their messages,
// artifacts and API tokens. Plain structs and an abstract interface, so the
// embedded SQLite store can later be joined by a PostgreSQL one shared by
// several workers; nothing here knows about protobuf (job parameters and
// dataset metadata are opaque bytes the API layer serializes).
//
// Times are microseconds since the Unix epoch. Ids are server-made (see
// safe_names.h) and every method validates the ids and names it is given.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"

namespace asbuilt::storage {

enum class DatasetKind { kPointCloud, kImageSet, kDesignModel, kPipeCatalog };
std::string_view DatasetKindName(DatasetKind kind);  // "point_cloud", "image_set", ...
std::optional<DatasetKind> ParseDatasetKind(std::string_view name);

enum class JobState { kQueued, kRunning, kSucceeded, kFailed, kCancelled };
std::string_view JobStateName(JobState state);  // "queued", "running", ...
std::optional<JobState> ParseJobState(std::string_view name);
bool IsTerminal(JobState state);
// queued->running|cancelled|failed, running->succeeded|failed|cancelled|queued.
bool IsLegalTransition(JobState from, JobState to);

enum class MessageLevel { kInfo, kWarning, kError };
std::string_view MessageLevelName(MessageLevel level);

struct DatasetFile {
  std::string name;        // display name (ValidateName), e.g. "IMG_0001.JPG"
  std::string sha256;      // blob holding the bytes
  uint64_t size = 0;
  std::string media_type;  // e.g. "application/vnd.las"
};

struct DatasetRecord {
  std::string id;  // ds_...
  std::string name;
  DatasetKind kind = DatasetKind::kPointCloud;
  std::string owner;                // API token id, "" for the local user
  int64_t created_at_us = 0;        // assigned by the store when 0
  std::vector<DatasetFile> files;   // one for a cloud, many for an image set
  std::string metadata;             // opaque (serialized header summary)
  // Provenance: the job (and its artifact) that produced it; "" for uploads.
  std::string source_job_id;
  std::string source_artifact;
};

struct UploadRecord {
  std::string id;  // up_...
  std::string owner;
  std::string dataset_name;
  DatasetKind kind = DatasetKind::kPointCloud;
  std::string file_name;
  std::string media_type;
  uint64_t expected_size = 0;
  std::string expected_sha256;      // "" when not declared
  uint64_t acknowledged_bytes = 0;  // mirrors the staging file; never goes back
  std::string metadata;             // opaque
  int64_t created_at_us = 0;
  int64_t updated_at_us = 0;
};

struct JobRecord {
  std::string id;    // job_...
  std::string type;  // "reconstruct", "measure", ... ([a-z0-9_], 1..64)
  std::string params;  // opaque serialized parameter message
  std::vector<std::string> input_dataset_ids;
  std::vector<std::string> depends_on;  // job ids that must succeed first
  int priority = 0;                     // higher runs first; FIFO within a priority
  JobState state = JobState::kQueued;
  std::string stage;
  double fraction = 0.0;
  int attempts = 0;  // times the job was interrupted and re-queued
  std::string owner;
  std::string worker;  // who runs it, while running
  bool cancel_requested = false;
  std::optional<Error> error;  // set when failed
  int64_t created_at_us = 0;
  int64_t started_at_us = 0;
  int64_t finished_at_us = 0;
  int64_t updated_at_us = 0;
};

struct JobMessageRecord {
  std::string job_id;
  int64_t seq = 0;  // 1, 2, ... per job
  int64_t time_us = 0;
  MessageLevel level = MessageLevel::kInfo;
  std::string text;
};

struct ArtifactRecord {
  std::string id;  // art_...
  std::string job_id;
  std::string name;  // unique per job
  std::string media_type;
  std::string sha256;
  uint64_t size = 0;
  int64_t created_at_us = 0;
};

struct ApiTokenRecord {
  std::string id;  // tok_...
  std::string name;
  std::string token_sha256;  // the secret itself is never stored
  uint64_t quota_bytes = 0;  // 0: unlimited
  uint64_t used_bytes = 0;
  int64_t created_at_us = 0;
};

// How many jobs of one type are in one state (metrics, health).
struct JobCount {
  std::string type;
  JobState state = JobState::kQueued;
  int64_t count = 0;
};

// Data derived from a dataset that later jobs reuse (fit_pipes' preparation:
// normals, regions), keyed by what it was computed from and how.
struct DerivedBlobRecord {
  std::string key;     // 1..256 bytes of [A-Za-z0-9._:-], e.g. "prepare:v1:<dataset sha256>:<params hash>"
  std::string sha256;  // the blob holding it
  uint64_t size = 0;
  int64_t created_at_us = 0;
  int64_t last_used_at_us = 0;
};

template <typename T>
struct ListPage {
  std::vector<T> items;
  std::string next_page_token;  // "" on the last page
};

struct PageRequest {
  int page_size = 100;     // 1..1000
  std::string page_token;  // from the previous page, "" for the first
};

struct DatasetFilter {
  std::optional<DatasetKind> kind;
  std::string name_prefix;
  std::optional<std::string> owner;
  std::string source_job_id;  // "" = any; else only datasets that job registered
};

struct JobFilter {
  std::optional<JobState> state;
  std::string type;
  std::optional<std::string> owner;
};

inline constexpr int kMaxPageSize = 1000;
inline constexpr size_t kMaxMessageBytes = 4096;  // longer messages are cut

class MetadataStore {
 public:
  virtual ~MetadataStore() = default;

  // Datasets. Lists are newest first, paged by (created time, id), so items
  // inserted while a client pages never shift the pages it has not read yet.
  // Insert: kAlreadyExists for a taken id; kFailedPrecondition when a file's
  // blob is not stored.
  virtual Result<DatasetRecord> InsertDataset(DatasetRecord record) = 0;
  virtual Result<DatasetRecord> GetDataset(std::string_view id) = 0;
  virtual Result<ListPage<DatasetRecord>> ListDatasets(const DatasetFilter& filter, const PageRequest& page) = 0;
  virtual Status RenameDataset(std::string_view id, std::string_view name) = 0;
  // kFailedPrecondition while a queued or running job reads it.
  virtual Status DeleteDataset(std::string_view id) = 0;

  // Uploads in progress.
  virtual Result<UploadRecord> InsertUpload(UploadRecord record) = 0;
  virtual Result<UploadRecord> GetUpload(std::string_view id) = 0;
  // Raises acknowledged_bytes (a lower value is ignored: acknowledgements
  // never go back); kInvalidArgument beyond expected_size.
  virtual Status UpdateUploadAcknowledged(std::string_view id, uint64_t acknowledged_bytes) = 0;
  virtual Status DeleteUpload(std::string_view id) = 0;
  // Uploads not touched since the given time (for expiry).
  virtual Result<std::vector<UploadRecord>> ListStaleUploads(int64_t updated_before_us) = 0;

  // Jobs. Insert: inputs and dependencies must exist (kNotFound naming them).
  virtual Result<JobRecord> InsertJob(JobRecord record) = 0;
  virtual Result<JobRecord> GetJob(std::string_view id) = 0;
  // Newest first.
  virtual Result<ListPage<JobRecord>> ListJobs(const JobFilter& filter, const PageRequest& page) = 0;
  // One row per (type, state) that has jobs; one query however many jobs.
  virtual Result<std::vector<JobCount>> CountJobs() = 0;
  // Cheap (one UPDATE): records stage and fraction of a running job and says
  // whether cancellation was requested. kFailedPrecondition when not running.
  virtual Result<bool> UpdateJobProgress(std::string_view id, std::string_view stage, double fraction) = 0;
  // A validated state change (kFailedPrecondition for an illegal one, naming
  // both states). Into kFailed it records `error` (required); jobs waiting on
  // a job that fails or is cancelled fail too, with the reason.
  virtual Result<JobRecord> TransitionJob(std::string_view id, JobState to, std::optional<Error> error = {}) = 0;
  // Queued: cancelled now. Running: cancel_requested is set for the worker to
  // see in UpdateJobProgress. Finished: kFailedPrecondition.
  virtual Result<JobRecord> CancelJob(std::string_view id) = 0;
  virtual Result<int64_t> AppendJobMessage(std::string_view id, MessageLevel level, std::string_view text) = 0;
  // Messages with seq > after_seq, oldest first, at most `limit`.
  virtual Result<std::vector<JobMessageRecord>> ListJobMessages(std::string_view id, int64_t after_seq,
                                                                int limit) = 0;
  // Atomically takes the highest-priority, oldest queued job whose
  // dependencies all succeeded, marks it running for `worker`, and returns
  // it; nullopt when none is ready. First fails jobs whose dependency failed.
  virtual Result<std::optional<JobRecord>> ClaimNextJob(std::string_view worker) = 0;
  // At start-up: every running job (its server died) goes back to queued with
  // attempts+1 and a message; one already interrupted max_attempts times fails
  // instead, so a job that kills the server cannot do so forever. Returns how
  // many were re-queued.
  virtual Result<int> RequeueInterruptedJobs(int max_attempts) = 0;

  // What an earlier, interrupted run of a running job left: its artifacts
  // and the datasets it registered (except those a queued or running job
  // already reads), so the new run starts clean. kFailedPrecondition unless
  // the job is running. Returns how many records went.
  virtual Result<int> DeleteJobOutputs(std::string_view job_id) = 0;
  // Artifacts. Add: the job must exist, the blob must be stored
  // (kFailedPrecondition), the name must be new for the job (kAlreadyExists).
  virtual Result<ArtifactRecord> AddArtifact(ArtifactRecord record) = 0;
  virtual Result<std::vector<ArtifactRecord>> ListArtifacts(std::string_view job_id) = 0;
  virtual Result<ArtifactRecord> GetArtifact(std::string_view id) = 0;

  // API tokens: only SHA-256(secret) is stored.
  virtual Result<ApiTokenRecord> AddApiToken(std::string_view name, std::string_view secret, uint64_t quota_bytes) = 0;
  // kUnauthenticated for an unknown secret.
  virtual Result<ApiTokenRecord> FindApiToken(std::string_view secret) = 0;
  virtual Result<std::vector<ApiTokenRecord>> ListApiTokens() = 0;
  // Atomically adds `bytes` to the token's use; kResourceExhausted (nothing
  // charged) when that would pass its quota.
  virtual Status ChargeQuota(std::string_view token_id, uint64_t bytes) = 0;
  virtual Status ReleaseQuota(std::string_view token_id, uint64_t bytes) = 0;

  // Derived data cache. Put replaces an entry of the same key; the blob must
  // be stored (kFailedPrecondition). Get marks the entry used (nullopt when
  // absent). Prune drops the least recently used entries until the rest
  // total at most max_bytes; returns how many went.
  virtual Status PutDerivedBlob(const DerivedBlobRecord& record) = 0;
  virtual Result<std::optional<DerivedBlobRecord>> GetDerivedBlob(std::string_view key) = 0;
  virtual Result<int> PruneDerivedBlobs(uint64_t max_bytes) = 0;

  // Every blob a dataset, an artifact or a derived entry refers to (garbage
  // collection keeps these).
  virtual Result<std::vector<std::string>> ListReferencedBlobs() = 0;
};

}  // namespace asbuilt::storage
