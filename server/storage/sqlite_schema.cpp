#include "server/storage/sqlite_schema.h"

#include <array>
#include <string>

namespace asbuilt::storage {
namespace {

// Append only: a released migration is never edited, a change is a new one.
constexpr std::array<const char*, 3> kMigrations = {
    // 1: the first schema.
    R"sql(
CREATE TABLE datasets (
  id TEXT PRIMARY KEY,
  name TEXT NOT NULL,
  kind TEXT NOT NULL,
  owner TEXT NOT NULL,
  created_at INTEGER NOT NULL,
  metadata BLOB NOT NULL
);
CREATE INDEX datasets_by_time ON datasets(created_at DESC, id DESC);
CREATE TABLE dataset_files (
  dataset_id TEXT NOT NULL REFERENCES datasets(id) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  name TEXT NOT NULL,
  sha256 TEXT NOT NULL,
  size INTEGER NOT NULL,
  media_type TEXT NOT NULL,
  PRIMARY KEY (dataset_id, position)
);
CREATE INDEX dataset_files_by_blob ON dataset_files(sha256);
CREATE TABLE uploads (
  id TEXT PRIMARY KEY,
  owner TEXT NOT NULL,
  dataset_name TEXT NOT NULL,
  kind TEXT NOT NULL,
  file_name TEXT NOT NULL,
  media_type TEXT NOT NULL,
  expected_size INTEGER NOT NULL,
  expected_sha256 TEXT NOT NULL,
  acknowledged INTEGER NOT NULL,
  metadata BLOB NOT NULL,
  created_at INTEGER NOT NULL,
  updated_at INTEGER NOT NULL
);
CREATE INDEX uploads_by_update ON uploads(updated_at);
CREATE TABLE jobs (
  seq INTEGER PRIMARY KEY AUTOINCREMENT,
  id TEXT NOT NULL UNIQUE,
  type TEXT NOT NULL,
  params BLOB NOT NULL,
  priority INTEGER NOT NULL,
  state TEXT NOT NULL,
  stage TEXT NOT NULL,
  fraction REAL NOT NULL,
  attempts INTEGER NOT NULL,
  owner TEXT NOT NULL,
  worker TEXT NOT NULL,
  cancel_requested INTEGER NOT NULL,
  error_code TEXT,
  error_message TEXT,
  created_at INTEGER NOT NULL,
  started_at INTEGER NOT NULL,
  finished_at INTEGER NOT NULL,
  updated_at INTEGER NOT NULL
);
CREATE INDEX jobs_queue ON jobs(state, priority DESC, seq);
CREATE TABLE job_inputs (
  job_id TEXT NOT NULL REFERENCES jobs(id),
  position INTEGER NOT NULL,
  dataset_id TEXT NOT NULL,
  PRIMARY KEY (job_id, position)
);
CREATE INDEX job_inputs_by_dataset ON job_inputs(dataset_id);
CREATE TABLE job_deps (
  job_id TEXT NOT NULL REFERENCES jobs(id),
  position INTEGER NOT NULL,
  dep_id TEXT NOT NULL REFERENCES jobs(id),
  PRIMARY KEY (job_id, position)
);
CREATE INDEX job_deps_by_dep ON job_deps(dep_id);
CREATE TABLE job_messages (
  job_id TEXT NOT NULL REFERENCES jobs(id),
  seq INTEGER NOT NULL,
  time INTEGER NOT NULL,
  level TEXT NOT NULL,
  text TEXT NOT NULL,
  PRIMARY KEY (job_id, seq)
);
CREATE TABLE artifacts (
  id TEXT PRIMARY KEY,
  job_id TEXT NOT NULL REFERENCES jobs(id),
  name TEXT NOT NULL,
  media_type TEXT NOT NULL,
  sha256 TEXT NOT NULL,
  size INTEGER NOT NULL,
  created_at INTEGER NOT NULL,
  UNIQUE (job_id, name)
);
CREATE INDEX artifacts_by_blob ON artifacts(sha256);
CREATE TABLE api_tokens (
  id TEXT PRIMARY KEY,
  name TEXT NOT NULL,
  token_sha256 TEXT NOT NULL UNIQUE,
  quota_bytes INTEGER NOT NULL,
  used_bytes INTEGER NOT NULL,
  created_at INTEGER NOT NULL
);
)sql",
    // 2: provenance of datasets a job registered (preprocess's cleaned cloud).
    R"sql(
ALTER TABLE datasets ADD COLUMN source_job_id TEXT NOT NULL DEFAULT '';
ALTER TABLE datasets ADD COLUMN source_artifact TEXT NOT NULL DEFAULT '';
CREATE INDEX datasets_by_source_job ON datasets(source_job_id) WHERE source_job_id != '';
)sql",
    // 3: the derived data cache (fit_pipes' per-dataset preparation).
    R"sql(
CREATE TABLE derived_blobs (
  key TEXT PRIMARY KEY,
  sha256 TEXT NOT NULL,
  size INTEGER NOT NULL,
  created_at INTEGER NOT NULL,
  last_used_at INTEGER NOT NULL
);
CREATE INDEX derived_blobs_by_use ON derived_blobs(last_used_at);
)sql",
};

}  // namespace

int LatestSchemaVersion() { return static_cast<int>(kMigrations.size()); }

Result<int> ReadSchemaVersion(SqliteConnection& connection) {
  if (auto st = connection.Exec("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)"); !st.ok()) {
    return st.error();
  }
  auto query = connection.Query("SELECT MAX(version) FROM schema_version");
  if (!query.ok()) return query.error();
  auto row = query->Step();
  if (!row.ok()) return row.error();
  return (*row && !query->IsNull(0)) ? static_cast<int>(query->Int(0)) : 0;
}

Status MigrateSchema(SqliteConnection& connection) {
  auto version = ReadSchemaVersion(connection);
  if (!version.ok()) return version.error();
  if (*version > LatestSchemaVersion()) {
    return MakeError(ErrorCode::kFailedPrecondition,
                     connection.path().string() + ": database schema version " + std::to_string(*version) +
                         " is newer than this server understands (" + std::to_string(LatestSchemaVersion()) +
                         "); run a newer asbuiltd");
  }
  for (int next = *version + 1; next <= LatestSchemaVersion(); ++next) {
    auto tx = SqliteTransaction::Begin(connection, true);
    if (!tx.ok()) return tx.error();
    if (auto st = connection.Exec(kMigrations[static_cast<size_t>(next - 1)]); !st.ok()) return st;
    auto record = connection.Query("INSERT INTO schema_version (version) VALUES (?)");
    if (!record.ok()) return record.error();
    if (auto st = record->Bind(1, int64_t{next}).Run(); !st.ok()) return st;
    if (auto st = tx->Commit(); !st.ok()) return st;
  }
  return Status::Ok();
}

}  // namespace asbuilt::storage
