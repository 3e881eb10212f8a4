// The embedded MetadataStore: one SQLite database in WAL mode.
//
// Threads: all writes go through one connection under a mutex (SQLite allows
// one writer at a time anyway, and serializing in-process avoids busy
// retries); reads use a pool of connections, one per concurrently reading
// thread, so a GetJob never waits behind a writer's fsync: WAL gives each
// read transaction a consistent snapshot while a write commits.
//
// Durability: synchronous=FULL, so a method that returned has its change on
// disk (see sqlite_connection.cpp and docs/storage.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "server/storage/metadata_store.h"
#include "server/storage/sqlite_connection.h"

namespace asbuilt::storage {

struct SqliteMetadataStoreOptions {
  // When set, datasets and artifacts may only refer to blobs for which it
  // returns true (normally BlobStore::Exists).
  std::function<bool(std::string_view sha256)> blob_exists;
  // Microseconds since the epoch; the system clock when unset (tests pin it).
  std::function<int64_t()> now_us;
  // Called after a dataset was committed (an upload completed, a job
  // registered an output): the server starts preparing its view. Must only
  // queue work, never block or call back into the store's writer.
  std::function<void(const DatasetRecord&)> on_dataset_inserted;
};

class SqliteMetadataStore final : public MetadataStore {
 public:
  // Creates or opens the database and applies schema migrations.
  static Result<std::unique_ptr<SqliteMetadataStore>> Open(const std::filesystem::path& path,
                                                           SqliteMetadataStoreOptions options = {});

  Result<DatasetRecord> InsertDataset(DatasetRecord record) override;
  Result<DatasetRecord> GetDataset(std::string_view id) override;
  Result<ListPage<DatasetRecord>> ListDatasets(const DatasetFilter& filter, const PageRequest& page) override;
  Status RenameDataset(std::string_view id, std::string_view name) override;
  Status DeleteDataset(std::string_view id) override;

  Result<UploadRecord> InsertUpload(UploadRecord record) override;
  Result<UploadRecord> GetUpload(std::string_view id) override;
  Status UpdateUploadAcknowledged(std::string_view id, uint64_t acknowledged_bytes) override;
  Status DeleteUpload(std::string_view id) override;
  Result<std::vector<UploadRecord>> ListStaleUploads(int64_t updated_before_us) override;

  Result<JobRecord> InsertJob(JobRecord record) override;
  Result<JobRecord> GetJob(std::string_view id) override;
  Result<ListPage<JobRecord>> ListJobs(const JobFilter& filter, const PageRequest& page) override;
  Result<std::vector<JobCount>> CountJobs() override;
  Status PutDerivedBlob(const DerivedBlobRecord& record) override;
  Result<std::optional<DerivedBlobRecord>> GetDerivedBlob(std::string_view key) override;
  Result<int> PruneDerivedBlobs(uint64_t max_bytes) override;
  Result<int> DeleteJobOutputs(std::string_view job_id) override;
  Result<bool> UpdateJobProgress(std::string_view id, std::string_view stage, double fraction) override;
  Result<JobRecord> TransitionJob(std::string_view id, JobState to, std::optional<Error> error = {}) override;
  Result<JobRecord> CancelJob(std::string_view id) override;
  Result<int64_t> AppendJobMessage(std::string_view id, MessageLevel level, std::string_view text) override;
  Result<std::vector<JobMessageRecord>> ListJobMessages(std::string_view id, int64_t after_seq, int limit) override;
  Result<std::optional<JobRecord>> ClaimNextJob(std::string_view worker) override;
  Result<int> RequeueInterruptedJobs(int max_attempts) override;

  Result<ArtifactRecord> AddArtifact(ArtifactRecord record) override;
  Result<std::vector<ArtifactRecord>> ListArtifacts(std::string_view job_id) override;
  Result<ArtifactRecord> GetArtifact(std::string_view id) override;

  Result<ApiTokenRecord> AddApiToken(std::string_view name, std::string_view secret, uint64_t quota_bytes) override;
  Result<ApiTokenRecord> FindApiToken(std::string_view secret) override;
  Result<std::vector<ApiTokenRecord>> ListApiTokens() override;
  Status ChargeQuota(std::string_view token_id, uint64_t bytes) override;
  Status ReleaseQuota(std::string_view token_id, uint64_t bytes) override;

  Result<std::vector<std::string>> ListReferencedBlobs() override;

  // PRAGMA integrity_check and foreign_key_check: kInvalidData with the first problems.
  Status CheckIntegrity();

 private:
  using Work = std::function<Status(SqliteConnection&)>;
  SqliteMetadataStore(std::filesystem::path path, SqliteMetadataStoreOptions options,
                      std::unique_ptr<SqliteConnection> writer);
  // Runs `work` in a read transaction on a pooled connection.
  Status ReadTx(const Work& work);
  // Runs `work` in a BEGIN IMMEDIATE transaction on the writer; commits when it succeeds.
  Status WriteTx(const Work& work);
  int64_t Now() const;
  bool BlobMissing(std::string_view sha256) const;
  // Fails queued jobs whose dependency failed or was cancelled, to a fixpoint.
  Status FailJobsWithFailedDependencies(SqliteConnection& c);
  Status SetJobState(SqliteConnection& c, const JobRecord& job, JobState to, const std::optional<Error>& error,
                     std::string_view worker = "");
  Result<int64_t> InsertMessage(SqliteConnection& c, std::string_view id, MessageLevel level, std::string_view text);

  std::filesystem::path path_;
  SqliteMetadataStoreOptions options_;
  std::mutex write_mutex_;
  std::unique_ptr<SqliteConnection> writer_;
  std::mutex pool_mutex_;
  std::vector<std::unique_ptr<SqliteConnection>> readers_;
};

}  // namespace asbuilt::storage
