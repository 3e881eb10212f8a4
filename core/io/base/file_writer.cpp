#include "core/io/base/file_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace asbuilt::io {

Result<std::unique_ptr<FileWriter>> FileWriter::Create(const std::string& path,
                                                       size_t buffer_size) {
  std::string temp = path + ".partial-" + std::to_string(::getpid());
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    return MakeError(ErrorCode::kIoError, path + ": cannot create: " + std::strerror(errno));
  }
  return std::unique_ptr<FileWriter>(
      new FileWriter(path, std::move(temp), fd, buffer_size < 4096 ? 4096 : buffer_size));
}

FileWriter::FileWriter(std::string path, std::string temp_path, int fd, size_t buffer_size)
    : path_(std::move(path)),
      temp_path_(std::move(temp_path)),
      fd_(fd),
      buffer_(new uint8_t[buffer_size]),
      capacity_(buffer_size) {}

FileWriter::~FileWriter() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(temp_path_.c_str());
}

bool FileWriter::Fail(std::string_view what) {
  if (!failed_) error_ = std::string(what) + ": " + std::strerror(errno);
  failed_ = true;
  return false;
}

bool FileWriter::Flush() {
  size_t done = 0;
  while (done < used_) {
    const ssize_t n = ::write(fd_, buffer_.get() + done, used_ - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return Fail("write failed");
    }
    done += static_cast<size_t>(n);
  }
  written_ += used_;
  used_ = 0;
  return true;
}

bool FileWriter::Write(const void* data, size_t n) {
  if (failed_) return false;
  const auto* p = static_cast<const uint8_t*>(data);
  while (n > 0) {
    if (used_ == capacity_ && !Flush()) return false;
    const size_t chunk = std::min(n, capacity_ - used_);
    std::memcpy(buffer_.get() + used_, p, chunk);
    used_ += chunk;
    p += chunk;
    n -= chunk;
  }
  return true;
}

Error FileWriter::error() const {
  return MakeError(ErrorCode::kIoError, path_ + ": " + (error_.empty() ? "write failed" : error_));
}

Status FileWriter::Commit() {
  if (committed_) return Status::Ok();
  if (!failed_) Flush();
  if (!failed_ && ::fsync(fd_) != 0) Fail("fsync failed");
  if (!failed_ && ::close(fd_) != 0) Fail("close failed");
  fd_ = -1;
  if (!failed_ && std::rename(temp_path_.c_str(), path_.c_str()) != 0) Fail("rename failed");
  if (failed_) return error();
  committed_ = true;
  return Status::Ok();
}

}  // namespace asbuilt::io
