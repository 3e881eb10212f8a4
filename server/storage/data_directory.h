// The server's data directory: one folder that holds everything durable.
//
//   <root>/lock      flock()ed by the one server using the directory; holds its pid
//   <root>/db/       the metadata database (SQLite + WAL)
//   <root>/blobs/    content-addressed blobs, blobs/ab/cdef... by SHA-256
//   <root>/uploads/  resumable uploads in progress (<id>.part, <id>.meta)
//   <root>/tmp/      temporary files, renamed into blobs/ when complete
//
// Directories are created owner-only (0700). The lock makes a second server
// on the same directory fail at start with the first one's pid, instead of
// two writers corrupting each other. tmp/ is emptied on open: only the lock
// holder writes there, so anything left is from a process that died.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string_view>

#include "core/common/error.h"
#include "server/storage/file_ops.h"

namespace asbuilt::storage {

struct DataDirectoryOptions {
  // Writes that would leave less than this free on the file system are refused
  // (kResourceExhausted): a full disk would also break SQLite and the logs.
  uint64_t min_free_bytes = uint64_t{1} << 30;
};

class DataDirectory {
 public:
  // Creates the layout if missing, takes the lock, cleans tmp/.
  static Result<std::unique_ptr<DataDirectory>> Open(const std::filesystem::path& root,
                                                     DataDirectoryOptions options = {});
  // $XDG_DATA_HOME/asbuilt, else $HOME/.local/share/asbuilt; kNotFound when neither is set.
  static Result<std::filesystem::path> DefaultRoot();

  DataDirectory(const DataDirectory&) = delete;
  DataDirectory& operator=(const DataDirectory&) = delete;
  ~DataDirectory() = default;  // closing the lock fd releases the flock

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path db_dir() const { return root_ / "db"; }
  std::filesystem::path blobs_dir() const { return root_ / "blobs"; }
  std::filesystem::path uploads_dir() const { return root_ / "uploads"; }
  std::filesystem::path tmp_dir() const { return root_ / "tmp"; }
  std::filesystem::path database_path() const { return db_dir() / "metadata.sqlite3"; }

  // Bytes available to this (unprivileged) user on the directory's file system.
  Result<uint64_t> AvailableBytes() const;
  // kResourceExhausted naming `what` when writing `bytes` more would leave less
  // than min_free_bytes free.
  Status CheckFreeSpace(uint64_t bytes, std::string_view what) const;
  uint64_t min_free_bytes() const { return options_.min_free_bytes; }

 private:
  DataDirectory(std::filesystem::path root, DataDirectoryOptions options, UniqueFd lock_fd)
      : root_(std::move(root)), options_(options), lock_fd_(std::move(lock_fd)) {}

  std::filesystem::path root_;
  DataDirectoryOptions options_;
  UniqueFd lock_fd_;
};

}  // namespace asbuilt::storage
