// A thin, typed wrapper over one sqlite3 connection: prepared statements are
// compiled once and cached, bound and reset by RAII, and every SQLite failure
// becomes an Error naming what was being done. Not thread-safe: the store
// gives each connection to one thread at a time.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>
#include <string_view>

#include "core/common/error.h"

struct sqlite3;
struct sqlite3_stmt;

namespace asbuilt::storage {

class SqliteConnection;

// One use of a cached statement: bind, step, read columns; reset on destruction.
class SqliteQuery {
 public:
  SqliteQuery(SqliteConnection* connection, sqlite3_stmt* stmt) : connection_(connection), stmt_(stmt) {}
  ~SqliteQuery();
  SqliteQuery(SqliteQuery&& other) noexcept : connection_(other.connection_), stmt_(other.stmt_) { other.stmt_ = nullptr; }
  SqliteQuery(const SqliteQuery&) = delete;
  SqliteQuery& operator=(const SqliteQuery&) = delete;
  SqliteQuery& operator=(SqliteQuery&&) = delete;

  // Parameters are 1-based like SQLite's.
  SqliteQuery& Bind(int index, int64_t value);
  SqliteQuery& Bind(int index, std::string_view text);
  SqliteQuery& BindBlob(int index, std::string_view bytes);
  SqliteQuery& BindDouble(int index, double value);
  SqliteQuery& BindNull(int index);

  // True while a row is available; false when done.
  Result<bool> Step();
  // Runs a statement that returns no rows.
  Status Run();

  // Steps through every remaining row, collecting column 0 as text.
  Result<std::vector<std::string>> TextColumn();

  int64_t Int(int column) const;
  double Double(int column) const;
  std::string Text(int column) const;  // also reads BLOB columns
  bool IsNull(int column) const;

 private:
  SqliteConnection* connection_;
  sqlite3_stmt* stmt_;
};

class SqliteConnection {
 public:
  // Opens (creating when allowed) the database, sets WAL, synchronous=FULL,
  // foreign keys and the busy timeout.
  static Result<std::unique_ptr<SqliteConnection>> Open(const std::filesystem::path& path, bool read_only);
  ~SqliteConnection();
  SqliteConnection(const SqliteConnection&) = delete;
  SqliteConnection& operator=(const SqliteConnection&) = delete;

  Status Exec(std::string_view sql);
  // The statement for this SQL text, compiled on first use.
  Result<SqliteQuery> Query(std::string_view sql);
  int64_t Changes() const;
  Error LastError(std::string_view what) const;
  const std::filesystem::path& path() const { return path_; }

 private:
  SqliteConnection(sqlite3* db, std::filesystem::path path) : db_(db), path_(std::move(path)) {}
  sqlite3* db_;
  std::filesystem::path path_;
  std::map<std::string, sqlite3_stmt*, std::less<>> statements_;
};

// BEGIN IMMEDIATE ... COMMIT; rolled back unless Commit() succeeded.
class SqliteTransaction {
 public:
  static Result<SqliteTransaction> Begin(SqliteConnection& connection, bool write);
  SqliteTransaction(SqliteTransaction&& other) noexcept : connection_(other.connection_) { other.connection_ = nullptr; }
  SqliteTransaction(const SqliteTransaction&) = delete;
  SqliteTransaction& operator=(const SqliteTransaction&) = delete;
  SqliteTransaction& operator=(SqliteTransaction&&) = delete;
  ~SqliteTransaction();
  Status Commit();

 private:
  explicit SqliteTransaction(SqliteConnection* connection) : connection_(connection) {}
  SqliteConnection* connection_;
};

}  // namespace asbuilt::storage
