#include "server/storage/data_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <string>
#include <system_error>

namespace asbuilt::storage {
namespace {

// The pid the current holder wrote into the lock file ("" when unreadable).
std::string ReadHolderPid(int fd) {
  char buffer[32] = {};
  const ssize_t n = ::pread(fd, buffer, sizeof(buffer) - 1, 0);
  if (n <= 0) return "";
  std::string pid(buffer, static_cast<size_t>(n));
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  for (char c : pid) {
    if (c < '0' || c > '9') return "";
  }
  return pid;
}

Result<UniqueFd> TakeLock(const std::filesystem::path& root) {
  const auto path = root / "lock";
  auto fd = OpenFile(path, O_RDWR | O_CREAT, 0600);
  if (!fd.ok()) return fd.error();
  if (::flock(fd->get(), LOCK_EX | LOCK_NB) != 0) {
    if (errno != EWOULDBLOCK) return ErrnoError(errno, path, "flock failed");
    const std::string pid = ReadHolderPid(fd->get());
    return MakeError(ErrorCode::kFailedPrecondition,
                     "data directory " + root.string() + " is in use by another server (pid " +
                         (pid.empty() ? std::string("unknown") : pid) + "); stop it or choose another directory");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd->get(), 0) != 0) return ErrnoError(errno, path, "ftruncate failed");
  if (auto st = PwriteAll(fd->get(), pid.data(), pid.size(), 0, path); !st.ok()) return st.error();
  return std::move(fd.value());
}

Status EmptyDirectory(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    std::filesystem::remove_all(entry.path(), ec);
    if (ec) return MakeError(ErrorCode::kIoError, entry.path().string() + ": cannot remove: " + ec.message());
  }
  if (ec) return MakeError(ErrorCode::kIoError, dir.string() + ": cannot list: " + ec.message());
  return Status::Ok();
}

}  // namespace

Result<std::unique_ptr<DataDirectory>> DataDirectory::Open(const std::filesystem::path& root,
                                                           DataDirectoryOptions options) {
  if (root.empty()) return MakeError(ErrorCode::kInvalidArgument, "data directory: empty path");
  std::error_code ec;
  const auto absolute = std::filesystem::absolute(root, ec);
  if (ec) return MakeError(ErrorCode::kInvalidArgument, root.string() + ": " + ec.message());
  // Parents (e.g. ~/.local/share) may be missing on a fresh account.
  std::filesystem::create_directories(absolute.parent_path(), ec);
  if (auto st = EnsurePrivateDirectory(absolute); !st.ok()) return st.error();
  auto lock = TakeLock(absolute);
  if (!lock.ok()) return lock.error();
  for (const char* sub : {"db", "blobs", "uploads", "tmp"}) {
    if (auto st = EnsurePrivateDirectory(absolute / sub); !st.ok()) return st.error();
  }
  if (auto st = EmptyDirectory(absolute / "tmp"); !st.ok()) return st.error();
  return std::unique_ptr<DataDirectory>(new DataDirectory(absolute, options, std::move(lock.value())));
}

Result<std::filesystem::path> DataDirectory::DefaultRoot() {
  const char* xdg = std::getenv("XDG_DATA_HOME");
  // The XDG spec says a relative XDG_DATA_HOME is invalid and must be ignored.
  if (xdg != nullptr && xdg[0] == '/') return std::filesystem::path(xdg) / "asbuilt";
  const char* home = std::getenv("HOME");
  if (home != nullptr && home[0] == '/') return std::filesystem::path(home) / ".local" / "share" / "asbuilt";
  return MakeError(ErrorCode::kNotFound,
                   "no default data directory: neither XDG_DATA_HOME nor HOME is an absolute path; "
                   "give the data directory explicitly");
}

Result<uint64_t> DataDirectory::AvailableBytes() const {
  struct statvfs vfs {};
  if (::statvfs(root_.c_str(), &vfs) != 0) return ErrnoError(errno, root_, "statvfs failed");
  return static_cast<uint64_t>(vfs.f_bavail) * static_cast<uint64_t>(vfs.f_frsize);
}

Status DataDirectory::CheckFreeSpace(uint64_t bytes, std::string_view what) const {
  auto available = AvailableBytes();
  if (!available.ok()) return available.error();
  const uint64_t free_after = *available > bytes ? *available - bytes : 0;
  if (*available < bytes || free_after < options_.min_free_bytes) {
    return MakeError(ErrorCode::kResourceExhausted,
                     std::string(what) + ": writing " + std::to_string(bytes) + " bytes would leave " +
                         std::to_string(free_after) + " bytes free in " + root_.string() +
                         ", below the reserve of " + std::to_string(options_.min_free_bytes));
  }
  return Status::Ok();
}

}  // namespace asbuilt::storage
