// Content-addressed blobs: every dataset file and artifact is stored once, as
// blobs/<first two hex digits>/<other 62> of its SHA-256.
//
// A blob is either complete or absent: data goes to a temporary file in tmp/,
// which is fsynced, made read-only and renamed into place, and the directory
// is fsynced; a crash at any point leaves at most a stray temporary, which the
// next DataDirectory::Open removes. The same content put twice is stored once.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"
#include "server/storage/data_directory.h"
#include "server/storage/file_ops.h"
#include "server/storage/sha256.h"

namespace asbuilt::storage {

struct BlobInfo {
  std::string sha256;
  uint64_t size = 0;
};

// An open blob: positional reads, so several downloads can share nothing.
class BlobReader {
 public:
  BlobReader(UniqueFd fd, BlobInfo info, std::filesystem::path path)
      : fd_(std::move(fd)), info_(std::move(info)), path_(std::move(path)) {}
  const BlobInfo& info() const { return info_; }
  uint64_t size() const { return info_.size; }
  int fd() const { return fd_.get(); }
  // Up to n bytes at offset; fewer only at the end of the blob, 0 at or past it.
  Result<size_t> ReadAt(uint64_t offset, void* buffer, size_t n) const;

 private:
  UniqueFd fd_;
  BlobInfo info_;
  std::filesystem::path path_;
};

class BlobStore;

// Streams one new blob in. Destroyed without Commit(), it leaves nothing behind.
class BlobWriter {
 public:
  ~BlobWriter();
  BlobWriter(const BlobWriter&) = delete;
  BlobWriter& operator=(const BlobWriter&) = delete;

  // kResourceExhausted when the disk reserve would be crossed; the first error sticks.
  Status Write(const void* data, size_t n);
  Status Write(std::string_view bytes) { return Write(bytes.data(), bytes.size()); }
  uint64_t bytes_written() const { return written_; }
  // Flushes, fsyncs, renames into place and fsyncs the directory.
  Result<BlobInfo> Commit();

 private:
  friend class BlobStore;
  BlobWriter(BlobStore* store, UniqueFd fd, std::filesystem::path temp_path);
  Status Flush();

  BlobStore* store_;
  UniqueFd fd_;
  std::filesystem::path temp_path_;
  Sha256 hasher_;
  std::vector<char> buffer_;
  uint64_t written_ = 0;
  uint64_t next_space_check_ = 0;
  bool done_ = false;
  Status failure_;
};

class BlobStore {
 public:
  explicit BlobStore(const DataDirectory& dir) : dir_(dir) {}

  // size_hint (bytes the caller expects to write) is checked against free space now.
  Result<std::unique_ptr<BlobWriter>> NewWriter(uint64_t size_hint = 0);
  Result<BlobInfo> PutBytes(std::string_view bytes);
  // Copies an outside file in (the source is left as it is).
  Result<BlobInfo> PutFile(const std::filesystem::path& source);
  // Moves a file that already lies on the data directory's file system (an
  // upload's .part) into the store without copying. `digest` must be the
  // caller's own hash of that file's current content.
  Result<BlobInfo> AdoptFile(const std::filesystem::path& file, const FileDigest& digest);

  // kInvalidArgument for a malformed hash, kNotFound for an absent blob.
  Result<BlobReader> Open(std::string_view sha256) const;
  bool Exists(std::string_view sha256) const;
  // Where a stored blob lies (read-only), for readers that take a path (the
  // point cloud readers, libarchive). kInvalidArgument for a malformed hash,
  // kNotFound for an absent blob.
  Result<std::filesystem::path> Path(std::string_view sha256) const;
  // Rehashes the blob: kInvalidData when its content no longer matches its name.
  Status Verify(std::string_view sha256) const;
  Status Remove(std::string_view sha256);
  // Every blob present (for garbage collection against the metadata store).
  Result<std::vector<BlobInfo>> List() const;

  const DataDirectory& directory() const { return dir_; }

 private:
  friend class BlobWriter;
  std::filesystem::path PathFor(std::string_view sha256) const;
  Result<BlobInfo> Install(const std::filesystem::path& temp, int fd, BlobInfo info);

  const DataDirectory& dir_;
};

}  // namespace asbuilt::storage
