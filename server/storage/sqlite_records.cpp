#include "server/storage/sqlite_records.h"

namespace asbuilt::storage {
namespace {

Error CorruptRow(std::string_view table, std::string_view id, std::string_view why) {
  return MakeError(ErrorCode::kInvalidData,
                   "metadata database: " + std::string(table) + " row " + std::string(id) + ": " + std::string(why));
}

Result<std::vector<std::string>> LoadIdList(SqliteConnection& c, std::string_view sql, std::string_view id) {
  auto q = c.Query(sql);
  if (!q.ok()) return q.error();
  q->Bind(1, id);
  auto id_column = q->TextColumn();
  if (!id_column.ok()) return id_column.error();
  std::vector<std::string> ids = std::move(*id_column);
  return ids;
}

}  // namespace

ErrorCode ErrorCodeFromName(std::string_view name) {
  // kInternal is the last enumerator (error.h); every code up to it has a name.
  for (int c = 0; c <= static_cast<int>(ErrorCode::kInternal); ++c) {
    if (ErrorCodeName(static_cast<ErrorCode>(c)) == name) return static_cast<ErrorCode>(c);
  }
  return ErrorCode::kInternal;
}

Result<std::optional<DatasetRecord>> LoadDataset(SqliteConnection& c, std::string_view id) {
  auto q = c.Query("SELECT id, name, kind, owner, created_at, metadata, source_job_id, source_artifact FROM datasets WHERE id = ?");
  if (!q.ok()) return q.error();
  q->Bind(1, id);
  auto row = q->Step();
  if (!row.ok()) return row.error();
  if (!*row) return std::optional<DatasetRecord>();
  DatasetRecord d;
  d.id = q->Text(0);
  d.name = q->Text(1);
  const auto kind = ParseDatasetKind(q->Text(2));
  if (!kind) return CorruptRow("datasets", id, "unknown kind " + q->Text(2));
  d.kind = *kind;
  d.owner = q->Text(3);
  d.created_at_us = q->Int(4);
  d.metadata = q->Text(5);
  d.source_job_id = q->Text(6);
  d.source_artifact = q->Text(7);
  auto files = c.Query("SELECT name, sha256, size, media_type FROM dataset_files WHERE dataset_id = ? ORDER BY position");
  if (!files.ok()) return files.error();
  files->Bind(1, id);
  while (true) {
    auto more = files->Step();
    if (!more.ok()) return more.error();
    if (!*more) break;
    d.files.push_back(DatasetFile{files->Text(0), files->Text(1), static_cast<uint64_t>(files->Int(2)), files->Text(3)});
  }
  return std::optional<DatasetRecord>(std::move(d));
}

Result<std::optional<UploadRecord>> LoadUpload(SqliteConnection& c, std::string_view id) {
  auto q = c.Query(
      "SELECT id, owner, dataset_name, kind, file_name, media_type, expected_size, expected_sha256, acknowledged, "
      "metadata, created_at, updated_at FROM uploads WHERE id = ?");
  if (!q.ok()) return q.error();
  q->Bind(1, id);
  auto row = q->Step();
  if (!row.ok()) return row.error();
  if (!*row) return std::optional<UploadRecord>();
  UploadRecord u;
  u.id = q->Text(0);
  u.owner = q->Text(1);
  u.dataset_name = q->Text(2);
  const auto kind = ParseDatasetKind(q->Text(3));
  if (!kind) return CorruptRow("uploads", id, "unknown kind " + q->Text(3));
  u.kind = *kind;
  u.file_name = q->Text(4);
  u.media_type = q->Text(5);
  u.expected_size = static_cast<uint64_t>(q->Int(6));
  u.expected_sha256 = q->Text(7);
  u.acknowledged_bytes = static_cast<uint64_t>(q->Int(8));
  u.metadata = q->Text(9);
  u.created_at_us = q->Int(10);
  u.updated_at_us = q->Int(11);
  return std::optional<UploadRecord>(std::move(u));
}

Result<std::optional<JobRecord>> LoadJob(SqliteConnection& c, std::string_view id) {
  auto q = c.Query(
      "SELECT id, type, params, priority, state, stage, fraction, attempts, owner, worker, cancel_requested, "
      "error_code, error_message, created_at, started_at, finished_at, updated_at FROM jobs WHERE id = ?");
  if (!q.ok()) return q.error();
  q->Bind(1, id);
  auto row = q->Step();
  if (!row.ok()) return row.error();
  if (!*row) return std::optional<JobRecord>();
  JobRecord j;
  j.id = q->Text(0);
  j.type = q->Text(1);
  j.params = q->Text(2);
  j.priority = static_cast<int>(q->Int(3));
  const auto state = ParseJobState(q->Text(4));
  if (!state) return CorruptRow("jobs", id, "unknown state " + q->Text(4));
  j.state = *state;
  j.stage = q->Text(5);
  j.fraction = q->Double(6);
  j.attempts = static_cast<int>(q->Int(7));
  j.owner = q->Text(8);
  j.worker = q->Text(9);
  j.cancel_requested = q->Int(10) != 0;
  if (!q->IsNull(11)) j.error = Error{ErrorCodeFromName(q->Text(11)), q->Text(12)};
  j.created_at_us = q->Int(13);
  j.started_at_us = q->Int(14);
  j.finished_at_us = q->Int(15);
  j.updated_at_us = q->Int(16);
  auto inputs = LoadIdList(c, "SELECT dataset_id FROM job_inputs WHERE job_id = ? ORDER BY position", id);
  if (!inputs.ok()) return inputs.error();
  j.input_dataset_ids = std::move(inputs.value());
  auto deps = LoadIdList(c, "SELECT dep_id FROM job_deps WHERE job_id = ? ORDER BY position", id);
  if (!deps.ok()) return deps.error();
  j.depends_on = std::move(deps.value());
  return std::optional<JobRecord>(std::move(j));
}

Result<std::optional<ArtifactRecord>> LoadArtifact(SqliteConnection& c, std::string_view id) {
  auto q = c.Query("SELECT id, job_id, name, media_type, sha256, size, created_at FROM artifacts WHERE id = ?");
  if (!q.ok()) return q.error();
  q->Bind(1, id);
  auto row = q->Step();
  if (!row.ok()) return row.error();
  if (!*row) return std::optional<ArtifactRecord>();
  return std::optional<ArtifactRecord>(ArtifactRecord{q->Text(0), q->Text(1), q->Text(2), q->Text(3), q->Text(4),
                                                      static_cast<uint64_t>(q->Int(5)), q->Int(6)});
}

Result<std::optional<ApiTokenRecord>> LoadApiTokenByHash(SqliteConnection& c, std::string_view token_sha256) {
  auto q = c.Query(
      "SELECT id, name, token_sha256, quota_bytes, used_bytes, created_at FROM api_tokens WHERE token_sha256 = ?");
  if (!q.ok()) return q.error();
  q->Bind(1, token_sha256);
  auto row = q->Step();
  if (!row.ok()) return row.error();
  if (!*row) return std::optional<ApiTokenRecord>();
  return std::optional<ApiTokenRecord>(ApiTokenRecord{q->Text(0), q->Text(1), q->Text(2),
                                                      static_cast<uint64_t>(q->Int(3)),
                                                      static_cast<uint64_t>(q->Int(4)), q->Int(5)});
}

}  // namespace asbuilt::storage
