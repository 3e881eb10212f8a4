// POSIX file primitives with typed errors, shared by the blob store, upload
// staging and the data directory: every failure names the path and the OS
// reason, and ENOSPC/EDQUOT become kResourceExhausted so a full disk reaches
// the client as a quota-style error rather than an I/O mystery.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/common/error.h"

namespace asbuilt::storage {

// Owns one file descriptor; closes it on destruction.
class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  ~UniqueFd();
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.release()) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept;
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }

 private:
  int fd_ = -1;
};

// An error for the current errno: "<path>: <what>: <strerror>".
Error ErrnoError(int err, const std::filesystem::path& path, std::string_view what);

Result<UniqueFd> OpenFile(const std::filesystem::path& path, int flags, unsigned mode = 0600);
Status WriteAll(int fd, const void* data, size_t n, const std::filesystem::path& path);
Status PwriteAll(int fd, const void* data, size_t n, uint64_t offset, const std::filesystem::path& path);
// Reads exactly n bytes at offset (kIoError naming the offset when the file is shorter).
Status PreadExact(int fd, void* data, size_t n, uint64_t offset, const std::filesystem::path& path);
Status SyncFile(int fd, const std::filesystem::path& path);
// fsync of a directory makes a rename or unlink inside it durable.
Status SyncDirectory(const std::filesystem::path& dir);
Result<uint64_t> FileSize(int fd, const std::filesystem::path& path);
// Creates the directory with mode 0700 if it is missing; refuses a non-directory.
Status EnsurePrivateDirectory(const std::filesystem::path& dir);
// rename(2) then fsync of the target's directory.
Status DurableRename(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace asbuilt::storage
