#include "server/storage/file_ops.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace asbuilt::storage {

UniqueFd::~UniqueFd() {
  if (fd_ >= 0) ::close(fd_);
}

UniqueFd& UniqueFd::operator=(UniqueFd&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.release();
  }
  return *this;
}

Error ErrnoError(int err, const std::filesystem::path& path, std::string_view what) {
  ErrorCode code = ErrorCode::kIoError;
  if (err == ENOSPC || err == EDQUOT) code = ErrorCode::kResourceExhausted;
  if (err == ENOENT) code = ErrorCode::kNotFound;
  std::string message = path.string();
  message += ": ";
  message += what;
  message += ": ";
  message += std::strerror(err);
  return MakeError(code, std::move(message));
}

Result<UniqueFd> OpenFile(const std::filesystem::path& path, int flags, unsigned mode) {
  int fd;
  do {
    fd = ::open(path.c_str(), flags | O_CLOEXEC, static_cast<mode_t>(mode));
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) return ErrnoError(errno, path, "cannot open");
  return UniqueFd(fd);
}

Status WriteAll(int fd, const void* data, size_t n, const std::filesystem::path& path) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) return ErrnoError(errno, path, "write failed");
    p += w;
    n -= static_cast<size_t>(w);
  }
  return Status::Ok();
}

Status PwriteAll(int fd, const void* data, size_t n, uint64_t offset, const std::filesystem::path& path) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::pwrite(fd, p, n, static_cast<off_t>(offset));
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) return ErrnoError(errno, path, "write at byte " + std::to_string(offset) + " failed");
    p += w;
    n -= static_cast<size_t>(w);
    offset += static_cast<uint64_t>(w);
  }
  return Status::Ok();
}

Status PreadExact(int fd, void* data, size_t n, uint64_t offset, const std::filesystem::path& path) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t r = ::pread(fd, p, n, static_cast<off_t>(offset));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return ErrnoError(errno, path, "read at byte " + std::to_string(offset) + " failed");
    if (r == 0) {
      return MakeError(ErrorCode::kIoError,
                       path.string() + ": file ends at byte " + std::to_string(offset) + ", " +
                           std::to_string(n) + " more bytes expected");
    }
    p += r;
    n -= static_cast<size_t>(r);
    offset += static_cast<uint64_t>(r);
  }
  return Status::Ok();
}

Status SyncFile(int fd, const std::filesystem::path& path) {
  if (::fsync(fd) != 0) return ErrnoError(errno, path, "fsync failed");
  return Status::Ok();
}

Status SyncDirectory(const std::filesystem::path& dir) {
  auto fd = OpenFile(dir, O_RDONLY | O_DIRECTORY);
  if (!fd.ok()) return fd.error();
  return SyncFile(fd->get(), dir);
}

Result<uint64_t> FileSize(int fd, const std::filesystem::path& path) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) return ErrnoError(errno, path, "fstat failed");
  return static_cast<uint64_t>(st.st_size);
}

Status EnsurePrivateDirectory(const std::filesystem::path& dir) {
  if (::mkdir(dir.c_str(), 0700) == 0) {
    // mkdir's mode is masked by the umask; we want exactly owner-only.
    if (::chmod(dir.c_str(), 0700) != 0) return ErrnoError(errno, dir, "chmod 0700 failed");
    return Status::Ok();
  }
  if (errno != EEXIST) return ErrnoError(errno, dir, "cannot create directory");
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) return ErrnoError(errno, dir, "stat failed");
  if (!S_ISDIR(st.st_mode)) {
    return MakeError(ErrorCode::kFailedPrecondition, dir.string() + ": exists and is not a directory");
  }
  return Status::Ok();
}

Status DurableRename(const std::filesystem::path& from, const std::filesystem::path& to) {
  if (::rename(from.c_str(), to.c_str()) != 0) {
    return ErrnoError(errno, from, "cannot rename to " + to.string());
  }
  return SyncDirectory(to.parent_path());
}

}  // namespace asbuilt::storage
