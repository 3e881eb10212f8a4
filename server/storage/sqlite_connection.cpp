#include "server/storage/sqlite_connection.h"

#include <sqlite3.h>

namespace asbuilt::storage {
namespace {

// How long a connection waits for another's lock (a checkpoint, a writer in
// another process such as a maintenance tool) before reporting busy.
constexpr int kBusyTimeoutMs = 10000;

ErrorCode CodeFor(int rc) {
  switch (rc & 0xFF) {
    case SQLITE_FULL: return ErrorCode::kResourceExhausted;
    case SQLITE_CONSTRAINT: return ErrorCode::kAlreadyExists;
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB: return ErrorCode::kInvalidData;
    case SQLITE_MISUSE:
    case SQLITE_RANGE: return ErrorCode::kInternal;
    default: return ErrorCode::kIoError;
  }
}

}  // namespace

SqliteQuery::~SqliteQuery() {
  if (stmt_ != nullptr) {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
}

SqliteQuery& SqliteQuery::Bind(int index, int64_t value) {
  sqlite3_bind_int64(stmt_, index, value);
  return *this;
}

SqliteQuery& SqliteQuery::Bind(int index, std::string_view text) {
  sqlite3_bind_text64(stmt_, index, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
  return *this;
}

SqliteQuery& SqliteQuery::BindBlob(int index, std::string_view bytes) {
  sqlite3_bind_blob64(stmt_, index, bytes.empty() ? "" : bytes.data(), bytes.size(), SQLITE_TRANSIENT);
  return *this;
}

SqliteQuery& SqliteQuery::BindDouble(int index, double value) {
  sqlite3_bind_double(stmt_, index, value);
  return *this;
}

SqliteQuery& SqliteQuery::BindNull(int index) {
  sqlite3_bind_null(stmt_, index);
  return *this;
}

Result<bool> SqliteQuery::Step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  return connection_->LastError(sqlite3_sql(stmt_));
}

Status SqliteQuery::Run() {
  auto row = Step();
  if (!row.ok()) return row.error();
  return Status::Ok();
}

int64_t SqliteQuery::Int(int column) const { return sqlite3_column_int64(stmt_, column); }
double SqliteQuery::Double(int column) const { return sqlite3_column_double(stmt_, column); }
bool SqliteQuery::IsNull(int column) const { return sqlite3_column_type(stmt_, column) == SQLITE_NULL; }

Result<std::vector<std::string>> SqliteQuery::TextColumn() {
  std::vector<std::string> values;
  for (;;) {
    auto row = Step();
    if (!row.ok()) return row.error();
    if (!*row) return values;
    values.push_back(Text(0));
  }
}

std::string SqliteQuery::Text(int column) const {
  const void* data = sqlite3_column_blob(stmt_, column);
  const int size = sqlite3_column_bytes(stmt_, column);
  if (data == nullptr || size <= 0) return {};
  return std::string(static_cast<const char*>(data), static_cast<size_t>(size));
}

Result<std::unique_ptr<SqliteConnection>> SqliteConnection::Open(const std::filesystem::path& path, bool read_only) {
  sqlite3* db = nullptr;
  // Readers open read-write too (WAL readers need the shared-memory index),
  // and query_only keeps them from writing.
  const int flags = (read_only ? SQLITE_OPEN_READWRITE : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) |
                    SQLITE_OPEN_NOMUTEX | SQLITE_OPEN_PRIVATECACHE;
  const int rc = sqlite3_open_v2(path.c_str(), &db, flags, nullptr);
  if (rc != SQLITE_OK) {
    Error error = MakeError(CodeFor(rc), path.string() + ": cannot open database: " +
                                             (db ? sqlite3_errmsg(db) : sqlite3_errstr(rc)));
    sqlite3_close(db);
    return error;
  }
  std::unique_ptr<SqliteConnection> connection(new SqliteConnection(db, path));
  sqlite3_busy_timeout(db, kBusyTimeoutMs);
  sqlite3_extended_result_codes(db, 1);
  // WAL: readers never block the writer or each other. synchronous=FULL:
  // every COMMIT fsyncs the WAL, so a committed job state or upload record
  // survives power loss, not just a process kill (NORMAL may lose the last
  // commits on power loss). The cost is one fsync per write transaction,
  // small next to the work each transaction records.
  const char* setup = read_only ? "PRAGMA foreign_keys=ON; PRAGMA query_only=ON;"
                                : "PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON;";
  if (auto st = connection->Exec(setup); !st.ok()) return st.error();
  if (!read_only) {
    auto mode = connection->Query("PRAGMA journal_mode");
    if (!mode.ok()) return mode.error();
    auto row = mode->Step();
    if (!row.ok()) return row.error();
    if (!*row || mode->Text(0) != "wal") {
      return MakeError(ErrorCode::kIoError, path.string() + ": the file system does not support SQLite's WAL mode");
    }
  }
  return connection;
}

SqliteConnection::~SqliteConnection() {
  for (auto& [sql, stmt] : statements_) sqlite3_finalize(stmt);
  sqlite3_close(db_);
}

Status SqliteConnection::Exec(std::string_view sql) {
  char* message = nullptr;
  const std::string text(sql);
  const int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &message);
  if (rc != SQLITE_OK) {
    Error error = MakeError(CodeFor(rc), path_.string() + ": " + (message ? message : sqlite3_errstr(rc)) +
                                             " (in: " + text.substr(0, 80) + ")");
    sqlite3_free(message);
    return error;
  }
  return Status::Ok();
}

Result<SqliteQuery> SqliteConnection::Query(std::string_view sql) {
  auto it = statements_.find(sql);
  if (it == statements_.end()) {
    sqlite3_stmt* stmt = nullptr;
    const int rc = sqlite3_prepare_v3(db_, sql.data(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT,
                                      &stmt, nullptr);
    if (rc != SQLITE_OK) return LastError(sql);
    it = statements_.emplace(std::string(sql), stmt).first;
  }
  return SqliteQuery(this, it->second);
}

int64_t SqliteConnection::Changes() const { return sqlite3_changes64(db_); }

Error SqliteConnection::LastError(std::string_view what) const {
  const int rc = sqlite3_extended_errcode(db_);
  std::string context(what.substr(0, 80));
  return MakeError(CodeFor(rc), path_.string() + ": " + sqlite3_errmsg(db_) + " (in: " + context + ")");
}

Result<SqliteTransaction> SqliteTransaction::Begin(SqliteConnection& connection, bool write) {
  // IMMEDIATE takes the write lock up front, so a read-modify-write
  // transaction never fails half-way on an upgrade.
  if (auto st = connection.Exec(write ? "BEGIN IMMEDIATE" : "BEGIN"); !st.ok()) return st.error();
  return SqliteTransaction(&connection);
}

SqliteTransaction::~SqliteTransaction() {
  if (connection_ != nullptr) (void)connection_->Exec("ROLLBACK");
}

Status SqliteTransaction::Commit() {
  SqliteConnection* connection = connection_;
  auto st = connection->Exec("COMMIT");
  if (st.ok()) connection_ = nullptr;
  return st;
}

}  // namespace asbuilt::storage
