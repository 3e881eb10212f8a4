#include "clients/cli/local_files.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace asbuilt::cli {

grpc::Status ErrnoStatus(std::string_view operation, const std::filesystem::path& path, int error_number) {
  grpc::StatusCode code = grpc::StatusCode::UNKNOWN;
  if (error_number == ENOENT || error_number == ENOTDIR) code = grpc::StatusCode::NOT_FOUND;
  if (error_number == EACCES || error_number == EPERM) code = grpc::StatusCode::PERMISSION_DENIED;
  if (error_number == ENOSPC || error_number == EDQUOT) code = grpc::StatusCode::RESOURCE_EXHAUSTED;
  return grpc::Status(code, fmt::format("{}: {}: {}", path.string(), operation, std::strerror(error_number)));
}

grpc::Status ReadTextFile(const std::filesystem::path& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return ErrnoStatus("open", path, errno);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return ErrnoStatus("read", path, errno);
  *text = buffer.str();
  return grpc::Status::OK;
}

grpc::Status WriteFileAtomically(const std::filesystem::path& path, const std::string& bytes) {
  std::filesystem::path temp = path;
  temp += fmt::format(".tmp-{}", ::getpid());
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return ErrnoStatus("create", temp, errno);
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error_number = errno;
      ::close(fd);
      ::unlink(temp.c_str());
      return ErrnoStatus("write", temp, error_number);
    }
    written += static_cast<size_t>(n);
  }
  const int sync_result = ::fsync(fd);
  const int sync_errno = errno;
  if (::close(fd) != 0 || sync_result != 0) {
    const int error_number = sync_result != 0 ? sync_errno : errno;
    ::unlink(temp.c_str());
    return ErrnoStatus("fsync", temp, error_number);
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int error_number = errno;
    ::unlink(temp.c_str());
    return ErrnoStatus("rename", path, error_number);
  }
  return grpc::Status::OK;
}

}  // namespace asbuilt::cli
