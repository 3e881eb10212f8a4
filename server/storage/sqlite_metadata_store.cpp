#include "server/storage/sqlite_metadata_store.h"

#include <chrono>

#include "server/storage/page_token.h"
#include "server/storage/safe_names.h"
#include "server/storage/sha256.h"
#include "server/storage/sqlite_records.h"
#include "server/storage/sqlite_schema.h"
#include "server/storage/sqlite_store_util.h"

namespace asbuilt::storage {
namespace {

Status ValidateDatasetFiles(const std::vector<DatasetFile>& files) {
  for (size_t i = 0; i < files.size(); ++i) {
    const std::string field = "files[" + std::to_string(i) + "]";
    if (auto st = ValidateName(files[i].name, field + ".name"); !st.ok()) return st;
    if (!IsSha256Hex(files[i].sha256)) {
      return MakeError(ErrorCode::kInvalidArgument, field + ".sha256: not 64 lowercase hex digits");
    }
    if (auto st = CheckFitsInt64(files[i].size, field + ".size"); !st.ok()) return st;
  }
  return Status::Ok();
}

}  // namespace

Result<std::unique_ptr<SqliteMetadataStore>> SqliteMetadataStore::Open(const std::filesystem::path& path,
                                                                       SqliteMetadataStoreOptions options) {
  auto writer = SqliteConnection::Open(path, false);
  if (!writer.ok()) return writer.error();
  if (auto st = MigrateSchema(**writer); !st.ok()) return st.error();
  return std::unique_ptr<SqliteMetadataStore>(
      new SqliteMetadataStore(path, std::move(options), std::move(writer.value())));
}

SqliteMetadataStore::SqliteMetadataStore(std::filesystem::path path, SqliteMetadataStoreOptions options,
                                         std::unique_ptr<SqliteConnection> writer)
    : path_(std::move(path)), options_(std::move(options)), writer_(std::move(writer)) {}

int64_t SqliteMetadataStore::Now() const {
  if (options_.now_us) return options_.now_us();
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

bool SqliteMetadataStore::BlobMissing(std::string_view sha256) const {
  return options_.blob_exists && !options_.blob_exists(sha256);
}

Status SqliteMetadataStore::ReadTx(const Work& work) {
  std::unique_ptr<SqliteConnection> connection;
  {
    std::lock_guard lock(pool_mutex_);
    if (!readers_.empty()) {
      connection = std::move(readers_.back());
      readers_.pop_back();
    }
  }
  if (!connection) {
    auto opened = SqliteConnection::Open(path_, true);
    if (!opened.ok()) return opened.error();
    connection = std::move(opened.value());
  }
  Status result;
  {
    auto tx = SqliteTransaction::Begin(*connection, false);
    if (!tx.ok()) return tx.error();
    result = work(*connection);
    if (result.ok()) result = tx->Commit();
  }
  std::lock_guard lock(pool_mutex_);
  readers_.push_back(std::move(connection));
  return result;
}

Status SqliteMetadataStore::WriteTx(const Work& work) {
  std::lock_guard lock(write_mutex_);
  auto tx = SqliteTransaction::Begin(*writer_, true);
  if (!tx.ok()) return tx.error();
  if (auto st = work(*writer_); !st.ok()) return st;  // the transaction rolls back
  return tx->Commit();
}

// ---- datasets ----

Result<DatasetRecord> SqliteMetadataStore::InsertDataset(DatasetRecord record) {
  if (auto st = ValidateId(record.id, IdKind::kDataset, "dataset.id"); !st.ok()) return st.error();
  if (auto st = ValidateName(record.name, "dataset.name"); !st.ok()) return st.error();
  if (auto st = ValidateDatasetFiles(record.files); !st.ok()) return st.error();
  if (!record.source_job_id.empty() || !record.source_artifact.empty()) {
    if (auto st = ValidateId(record.source_job_id, IdKind::kJob, "dataset.source_job_id"); !st.ok()) return st.error();
    if (auto st = ValidateArtifactName(record.source_artifact, "dataset.source_artifact"); !st.ok()) return st.error();
  }
  for (const auto& file : record.files) {
    if (BlobMissing(file.sha256)) {
      return MakeError(ErrorCode::kFailedPrecondition,
                       "dataset " + record.id + ": file " + file.name + " refers to blob " + file.sha256 +
                           ", which is not stored");
    }
  }
  if (record.created_at_us == 0) record.created_at_us = Now();
  auto st = WriteTx([&](SqliteConnection& c) -> Status {
    auto existing = LoadDataset(c, record.id);
    if (!existing.ok()) return existing.error();
    if (*existing) return MakeError(ErrorCode::kAlreadyExists, "dataset " + record.id + " already exists");
    auto q = c.Query("INSERT INTO datasets (id, name, kind, owner, created_at, metadata, source_job_id, source_artifact) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
    if (!q.ok()) return q.error();
    q->Bind(1, record.id).Bind(2, record.name).Bind(3, DatasetKindName(record.kind)).Bind(4, record.owner);
    q->Bind(5, record.created_at_us).BindBlob(6, record.metadata);
    q->Bind(7, record.source_job_id).Bind(8, record.source_artifact);
    if (auto run = q->Run(); !run.ok()) return run;
    for (size_t i = 0; i < record.files.size(); ++i) {
      auto f = c.Query(
          "INSERT INTO dataset_files (dataset_id, position, name, sha256, size, media_type) VALUES (?, ?, ?, ?, ?, ?)");
      if (!f.ok()) return f.error();
      const auto& file = record.files[i];
      f->Bind(1, record.id).Bind(2, static_cast<int64_t>(i)).Bind(3, file.name).Bind(4, file.sha256);
      f->Bind(5, static_cast<int64_t>(file.size)).Bind(6, file.media_type);
      if (auto run = f->Run(); !run.ok()) return run;
    }
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  if (options_.on_dataset_inserted) options_.on_dataset_inserted(record);
  return record;
}

Result<DatasetRecord> SqliteMetadataStore::GetDataset(std::string_view id) {
  if (auto st = ValidateId(id, IdKind::kDataset, "dataset_id"); !st.ok()) return st.error();
  std::optional<DatasetRecord> found;
  auto st = ReadTx([&](SqliteConnection& c) -> Status {
    auto loaded = LoadDataset(c, id);
    if (!loaded.ok()) return loaded.error();
    found = std::move(loaded.value());
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  if (!found) return NotFoundError("dataset", id);
  return std::move(*found);
}

Result<ListPage<DatasetRecord>> SqliteMetadataStore::ListDatasets(const DatasetFilter& filter,
                                                                  const PageRequest& page) {
  if (auto st = ValidatePageSize(page.page_size); !st.ok()) return st.error();
  std::optional<TimeIdCursor> cursor;
  if (!page.page_token.empty()) {
    auto decoded = DecodeTimeIdToken(page.page_token, IdKind::kDataset);
    if (!decoded.ok()) return decoded.error();
    cursor = std::move(decoded.value());
  }
  ListPage<DatasetRecord> result;
  auto st = ReadTx([&](SqliteConnection& c) -> Status {
    // One statement for every filter combination: unset filters bind NULL/''.
    auto q = c.Query(
        "SELECT id FROM datasets WHERE (?1 IS NULL OR kind = ?1) AND (?2 IS NULL OR owner = ?2) "
        "AND (?3 = '' OR substr(name, 1, length(?3)) = ?3) AND (?4 IS NULL OR (created_at, id) < (?4, ?5)) "
        "AND (?7 = '' OR source_job_id = ?7) ORDER BY created_at DESC, id DESC LIMIT ?6");
    if (!q.ok()) return q.error();
    if (filter.kind) q->Bind(1, DatasetKindName(*filter.kind)); else q->BindNull(1);
    if (filter.owner) q->Bind(2, *filter.owner); else q->BindNull(2);
    q->Bind(3, filter.name_prefix);
    if (cursor) q->Bind(4, cursor->time_us).Bind(5, cursor->id); else q->BindNull(4).BindNull(5);
    q->Bind(6, int64_t{page.page_size} + 1);  // one more tells whether a next page exists
    q->Bind(7, filter.source_job_id);
    auto id_column = q->TextColumn();
    if (!id_column.ok()) return id_column.error();
    std::vector<std::string> ids = std::move(*id_column);
    const bool more = ids.size() > static_cast<size_t>(page.page_size);
    if (more) ids.pop_back();
    for (const auto& id : ids) {
      auto loaded = LoadDataset(c, id);
      if (!loaded.ok()) return loaded.error();
      if (*loaded) result.items.push_back(std::move(**loaded));
    }
    if (more && !result.items.empty()) {
      result.next_page_token = EncodeTimeIdToken({result.items.back().created_at_us, result.items.back().id});
    }
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  return result;
}

Status SqliteMetadataStore::RenameDataset(std::string_view id, std::string_view name) {
  if (auto st = ValidateId(id, IdKind::kDataset, "dataset_id"); !st.ok()) return st;
  if (auto st = ValidateName(name, "dataset.name"); !st.ok()) return st;
  return WriteTx([&](SqliteConnection& c) -> Status {
    auto q = c.Query("UPDATE datasets SET name = ? WHERE id = ?");
    if (!q.ok()) return q.error();
    if (auto run = q->Bind(1, name).Bind(2, id).Run(); !run.ok()) return run;
    if (c.Changes() == 0) return NotFoundError("dataset", id);
    return Status::Ok();
  });
}

Status SqliteMetadataStore::DeleteDataset(std::string_view id) {
  if (auto st = ValidateId(id, IdKind::kDataset, "dataset_id"); !st.ok()) return st;
  return WriteTx([&](SqliteConnection& c) -> Status {
    auto users = c.Query(
        "SELECT j.id FROM job_inputs i JOIN jobs j ON j.id = i.job_id WHERE i.dataset_id = ? "
        "AND j.state IN ('queued', 'running') LIMIT 1");
    if (!users.ok()) return users.error();
    users->Bind(1, id);
    auto row = users->Step();
    if (!row.ok()) return row.error();
    if (*row) {
      return MakeError(ErrorCode::kFailedPrecondition, "dataset " + std::string(id) + " is an input of job " +
                                                           users->Text(0) + ", which has not finished");
    }
    auto q = c.Query("DELETE FROM datasets WHERE id = ?");
    if (!q.ok()) return q.error();
    if (auto run = q->Bind(1, id).Run(); !run.ok()) return run;
    if (c.Changes() == 0) return NotFoundError("dataset", id);
    return Status::Ok();
  });
}

// ---- uploads ----

Result<UploadRecord> SqliteMetadataStore::InsertUpload(UploadRecord record) {
  if (auto st = ValidateId(record.id, IdKind::kUpload, "upload.id"); !st.ok()) return st.error();
  if (auto st = ValidateName(record.dataset_name, "upload.dataset_name"); !st.ok()) return st.error();
  if (auto st = ValidateName(record.file_name, "upload.file_name"); !st.ok()) return st.error();
  if (!record.expected_sha256.empty() && !IsSha256Hex(record.expected_sha256)) {
    return MakeError(ErrorCode::kInvalidArgument, "upload.sha256: not 64 lowercase hex digits");
  }
  if (auto st = CheckFitsInt64(record.expected_size, "upload.size"); !st.ok()) return st.error();
  record.acknowledged_bytes = 0;
  record.created_at_us = record.updated_at_us = Now();
  auto st = WriteTx([&](SqliteConnection& c) -> Status {
    auto existing = LoadUpload(c, record.id);
    if (!existing.ok()) return existing.error();
    if (*existing) return MakeError(ErrorCode::kAlreadyExists, "upload " + record.id + " already exists");
    auto q = c.Query(
        "INSERT INTO uploads (id, owner, dataset_name, kind, file_name, media_type, expected_size, expected_sha256, "
        "acknowledged, metadata, created_at, updated_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, 0, ?, ?, ?)");
    if (!q.ok()) return q.error();
    q->Bind(1, record.id).Bind(2, record.owner).Bind(3, record.dataset_name).Bind(4, DatasetKindName(record.kind));
    q->Bind(5, record.file_name).Bind(6, record.media_type).Bind(7, static_cast<int64_t>(record.expected_size));
    q->Bind(8, record.expected_sha256).BindBlob(9, record.metadata).Bind(10, record.created_at_us);
    q->Bind(11, record.updated_at_us);
    return q->Run();
  });
  if (!st.ok()) return st.error();
  return record;
}

Result<UploadRecord> SqliteMetadataStore::GetUpload(std::string_view id) {
  if (auto st = ValidateId(id, IdKind::kUpload, "upload_id"); !st.ok()) return st.error();
  std::optional<UploadRecord> found;
  auto st = ReadTx([&](SqliteConnection& c) -> Status {
    auto loaded = LoadUpload(c, id);
    if (!loaded.ok()) return loaded.error();
    found = std::move(loaded.value());
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  if (!found) return NotFoundError("upload", id);
  return std::move(*found);
}

Status SqliteMetadataStore::UpdateUploadAcknowledged(std::string_view id, uint64_t acknowledged_bytes) {
  if (auto st = ValidateId(id, IdKind::kUpload, "upload_id"); !st.ok()) return st;
  if (auto st = CheckFitsInt64(acknowledged_bytes, "acknowledged"); !st.ok()) return st;
  const int64_t now = Now();
  return WriteTx([&](SqliteConnection& c) -> Status {
    auto q = c.Query("UPDATE uploads SET acknowledged = MAX(acknowledged, ?1), updated_at = ?2 "
                     "WHERE id = ?3 AND ?1 <= expected_size");
    if (!q.ok()) return q.error();
    if (auto run = q->Bind(1, static_cast<int64_t>(acknowledged_bytes)).Bind(2, now).Bind(3, id).Run(); !run.ok()) {
      return run;
    }
    if (c.Changes() > 0) return Status::Ok();
    auto existing = LoadUpload(c, id);
    if (!existing.ok()) return existing.error();
    if (!*existing) return NotFoundError("upload", id);
    return MakeError(ErrorCode::kInvalidArgument, "acknowledged: " + std::to_string(acknowledged_bytes) +
                                                      " is beyond the upload's size of " +
                                                      std::to_string((*existing)->expected_size));
  });
}

Status SqliteMetadataStore::DeleteUpload(std::string_view id) {
  if (auto st = ValidateId(id, IdKind::kUpload, "upload_id"); !st.ok()) return st;
  return WriteTx([&](SqliteConnection& c) -> Status {
    auto q = c.Query("DELETE FROM uploads WHERE id = ?");
    if (!q.ok()) return q.error();
    if (auto run = q->Bind(1, id).Run(); !run.ok()) return run;
    if (c.Changes() == 0) return NotFoundError("upload", id);
    return Status::Ok();
  });
}

Result<std::vector<UploadRecord>> SqliteMetadataStore::ListStaleUploads(int64_t updated_before_us) {
  std::vector<UploadRecord> uploads;
  auto st = ReadTx([&](SqliteConnection& c) -> Status {
    auto q = c.Query("SELECT id FROM uploads WHERE updated_at < ? ORDER BY updated_at");
    if (!q.ok()) return q.error();
    q->Bind(1, updated_before_us);
    auto id_column = q->TextColumn();
    if (!id_column.ok()) return id_column.error();
    std::vector<std::string> ids = std::move(*id_column);
    for (const auto& id : ids) {
      auto loaded = LoadUpload(c, id);
      if (!loaded.ok()) return loaded.error();
      if (*loaded) uploads.push_back(std::move(**loaded));
    }
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  return uploads;
}

// ---- artifacts ----

Result<ArtifactRecord> SqliteMetadataStore::AddArtifact(ArtifactRecord record) {
  if (auto st = ValidateId(record.id, IdKind::kArtifact, "artifact.id"); !st.ok()) return st.error();
  if (auto st = ValidateId(record.job_id, IdKind::kJob, "artifact.job_id"); !st.ok()) return st.error();
  if (auto st = ValidateArtifactName(record.name, "artifact.name"); !st.ok()) return st.error();
  if (!IsSha256Hex(record.sha256)) {
    return MakeError(ErrorCode::kInvalidArgument, "artifact.sha256: not 64 lowercase hex digits");
  }
  if (auto st = CheckFitsInt64(record.size, "artifact.size"); !st.ok()) return st.error();
  if (BlobMissing(record.sha256)) {
    return MakeError(ErrorCode::kFailedPrecondition,
                     "artifact " + record.name + ": blob " + record.sha256 + " is not stored; write the blob first");
  }
  record.created_at_us = Now();
  auto st = WriteTx([&](SqliteConnection& c) -> Status {
    auto job = LoadJob(c, record.job_id);
    if (!job.ok()) return job.error();
    if (!*job) return NotFoundError("job", record.job_id);
    auto dup = c.Query("SELECT 1 FROM artifacts WHERE id = ?1 OR (job_id = ?2 AND name = ?3)");
    if (!dup.ok()) return dup.error();
    dup->Bind(1, record.id).Bind(2, record.job_id).Bind(3, record.name);
    auto row = dup->Step();
    if (!row.ok()) return row.error();
    if (*row) {
      return MakeError(ErrorCode::kAlreadyExists,
                       "job " + record.job_id + " already has an artifact " + record.name + " (or id " + record.id + ")");
    }
    auto q = c.Query(
        "INSERT INTO artifacts (id, job_id, name, media_type, sha256, size, created_at) VALUES (?, ?, ?, ?, ?, ?, ?)");
    if (!q.ok()) return q.error();
    q->Bind(1, record.id).Bind(2, record.job_id).Bind(3, record.name).Bind(4, record.media_type);
    q->Bind(5, record.sha256).Bind(6, static_cast<int64_t>(record.size)).Bind(7, record.created_at_us);
    return q->Run();
  });
  if (!st.ok()) return st.error();
  return record;
}

Result<std::vector<ArtifactRecord>> SqliteMetadataStore::ListArtifacts(std::string_view job_id) {
  if (auto st = ValidateId(job_id, IdKind::kJob, "job_id"); !st.ok()) return st.error();
  std::vector<ArtifactRecord> artifacts;
  auto st = ReadTx([&](SqliteConnection& c) -> Status {
    auto job = LoadJob(c, job_id);
    if (!job.ok()) return job.error();
    if (!*job) return NotFoundError("job", job_id);
    auto q = c.Query("SELECT id FROM artifacts WHERE job_id = ? ORDER BY created_at, name");
    if (!q.ok()) return q.error();
    q->Bind(1, job_id);
    auto id_column = q->TextColumn();
    if (!id_column.ok()) return id_column.error();
    std::vector<std::string> ids = std::move(*id_column);
    for (const auto& id : ids) {
      auto loaded = LoadArtifact(c, id);
      if (!loaded.ok()) return loaded.error();
      if (*loaded) artifacts.push_back(std::move(**loaded));
    }
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  return artifacts;
}

Result<ArtifactRecord> SqliteMetadataStore::GetArtifact(std::string_view id) {
  if (auto st = ValidateId(id, IdKind::kArtifact, "artifact_id"); !st.ok()) return st.error();
  std::optional<ArtifactRecord> found;
  auto st = ReadTx([&](SqliteConnection& c) -> Status {
    auto loaded = LoadArtifact(c, id);
    if (!loaded.ok()) return loaded.error();
    found = std::move(loaded.value());
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  if (!found) return NotFoundError("artifact", id);
  return std::move(*found);
}

// ---- API tokens ----

Result<ApiTokenRecord> SqliteMetadataStore::AddApiToken(std::string_view name, std::string_view secret,
                                                        uint64_t quota_bytes) {
  if (auto st = ValidateName(name, "token.name"); !st.ok()) return st.error();
  // Short secrets could be brute-forced from their hash; ours are 68 characters.
  if (secret.size() < 32) return MakeError(ErrorCode::kInvalidArgument, "token: a secret needs at least 32 characters");
  if (auto st = CheckFitsInt64(quota_bytes, "token.quota_bytes"); !st.ok()) return st.error();
  ApiTokenRecord record{NewId(IdKind::kApiToken), std::string(name), Sha256Hex(secret), quota_bytes, 0, Now()};
  auto st = WriteTx([&](SqliteConnection& c) -> Status {
    auto existing = LoadApiTokenByHash(c, record.token_sha256);
    if (!existing.ok()) return existing.error();
    if (*existing) return MakeError(ErrorCode::kAlreadyExists, "token: this secret is already registered");
    auto q = c.Query(
        "INSERT INTO api_tokens (id, name, token_sha256, quota_bytes, used_bytes, created_at) VALUES (?, ?, ?, ?, 0, ?)");
    if (!q.ok()) return q.error();
    q->Bind(1, record.id).Bind(2, record.name).Bind(3, record.token_sha256);
    q->Bind(4, static_cast<int64_t>(record.quota_bytes)).Bind(5, record.created_at_us);
    return q->Run();
  });
  if (!st.ok()) return st.error();
  return record;
}

Result<ApiTokenRecord> SqliteMetadataStore::FindApiToken(std::string_view secret) {
  const std::string hash = Sha256Hex(secret);
  std::optional<ApiTokenRecord> found;
  auto st = ReadTx([&](SqliteConnection& c) -> Status {
    auto loaded = LoadApiTokenByHash(c, hash);
    if (!loaded.ok()) return loaded.error();
    found = std::move(loaded.value());
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  if (!found) return MakeError(ErrorCode::kUnauthenticated, "unknown API token");
  return std::move(*found);
}

Result<std::vector<ApiTokenRecord>> SqliteMetadataStore::ListApiTokens() {
  std::vector<ApiTokenRecord> tokens;
  auto st = ReadTx([&](SqliteConnection& c) -> Status {
    auto q = c.Query("SELECT token_sha256 FROM api_tokens ORDER BY created_at, id");
    if (!q.ok()) return q.error();
    std::vector<std::string> hashes;
    while (true) {
      auto row = q->Step();
      if (!row.ok()) return row.error();
      if (!*row) break;
      hashes.push_back(q->Text(0));
    }
    for (const auto& hash : hashes) {
      auto loaded = LoadApiTokenByHash(c, hash);
      if (!loaded.ok()) return loaded.error();
      if (*loaded) tokens.push_back(std::move(**loaded));
    }
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  return tokens;
}

Status SqliteMetadataStore::ChargeQuota(std::string_view token_id, uint64_t bytes) {
  if (auto st = ValidateId(token_id, IdKind::kApiToken, "token_id"); !st.ok()) return st;
  if (auto st = CheckFitsInt64(bytes, "bytes"); !st.ok()) return st;
  return WriteTx([&](SqliteConnection& c) -> Status {
    auto q = c.Query("SELECT quota_bytes, used_bytes FROM api_tokens WHERE id = ?");
    if (!q.ok()) return q.error();
    q->Bind(1, token_id);
    auto row = q->Step();
    if (!row.ok()) return row.error();
    if (!*row) return NotFoundError("token", token_id);
    const auto quota = static_cast<uint64_t>(q->Int(0));
    const auto used = static_cast<uint64_t>(q->Int(1));
    if (quota != 0 && (bytes > quota || used > quota - bytes)) {
      return MakeError(ErrorCode::kResourceExhausted,
                       "quota: token " + std::string(token_id) + " has used " + std::to_string(used) + " of " +
                           std::to_string(quota) + " bytes; " + std::to_string(bytes) + " more do not fit");
    }
    if (used + bytes > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
      return MakeError(ErrorCode::kResourceExhausted, "quota: usage counter would overflow");
    }
    auto update = c.Query("UPDATE api_tokens SET used_bytes = ? WHERE id = ?");
    if (!update.ok()) return update.error();
    return update->Bind(1, static_cast<int64_t>(used + bytes)).Bind(2, token_id).Run();
  });
}

Status SqliteMetadataStore::ReleaseQuota(std::string_view token_id, uint64_t bytes) {
  if (auto st = ValidateId(token_id, IdKind::kApiToken, "token_id"); !st.ok()) return st;
  if (auto st = CheckFitsInt64(bytes, "bytes"); !st.ok()) return st;
  return WriteTx([&](SqliteConnection& c) -> Status {
    auto q = c.Query("UPDATE api_tokens SET used_bytes = MAX(0, used_bytes - ?) WHERE id = ?");
    if (!q.ok()) return q.error();
    if (auto run = q->Bind(1, static_cast<int64_t>(bytes)).Bind(2, token_id).Run(); !run.ok()) return run;
    if (c.Changes() == 0) return NotFoundError("token", token_id);
    return Status::Ok();
  });
}

// ---- maintenance ----

Result<std::vector<std::string>> SqliteMetadataStore::ListReferencedBlobs() {
  std::vector<std::string> blobs;
  auto st = ReadTx([&](SqliteConnection& c) -> Status {
    auto q = c.Query("SELECT sha256 FROM dataset_files UNION SELECT sha256 FROM artifacts UNION SELECT sha256 FROM derived_blobs "
        "ORDER BY 1");
    if (!q.ok()) return q.error();
    while (true) {
      auto row = q->Step();
      if (!row.ok()) return row.error();
      if (!*row) break;
      blobs.push_back(q->Text(0));
    }
    return Status::Ok();
  });
  if (!st.ok()) return st.error();
  return blobs;
}

Status SqliteMetadataStore::CheckIntegrity() {
  return WriteTx([&](SqliteConnection& c) -> Status {
    auto integrity = c.Query("PRAGMA integrity_check");
    if (!integrity.ok()) return integrity.error();
    auto row = integrity->Step();
    if (!row.ok()) return row.error();
    if (!*row || integrity->Text(0) != "ok") {
      return MakeError(ErrorCode::kInvalidData, path_.string() + ": integrity check: " + (*row ? integrity->Text(0) : ""));
    }
    auto foreign = c.Query("PRAGMA foreign_key_check");
    if (!foreign.ok()) return foreign.error();
    auto bad = foreign->Step();
    if (!bad.ok()) return bad.error();
    if (*bad) {
      return MakeError(ErrorCode::kInvalidData,
                       path_.string() + ": foreign key check: table " + foreign->Text(0) + " refers to a missing row");
    }
    return Status::Ok();
  });
}

}  // namespace asbuilt::storage
