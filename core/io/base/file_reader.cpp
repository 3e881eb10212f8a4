#include "core/io/base/file_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace asbuilt::io {

Result<std::unique_ptr<FileReader>> FileReader::Open(const std::string& path, Progress progress,
                                                     size_t buffer_size) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    return MakeError(err == ENOENT ? ErrorCode::kNotFound : ErrorCode::kIoError,
                     path + ": cannot open: " + std::strerror(err));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return MakeError(ErrorCode::kIoError, path + ": not a regular file");
  }
#ifdef POSIX_FADV_SEQUENTIAL
  ::posix_fadvise(fd, 0, 0, POSIX_FADV_SEQUENTIAL);
#endif
  return std::unique_ptr<FileReader>(new FileReader(path, fd, static_cast<uint64_t>(st.st_size),
                                                    std::max<size_t>(buffer_size, 4096),
                                                    std::move(progress)));
}

FileReader::FileReader(std::string path, int fd, uint64_t size, size_t buffer_size,
                       Progress progress)
    : path_(std::move(path)),
      fd_(fd),
      file_size_(size),
      buffer_(new uint8_t[buffer_size]),
      capacity_(buffer_size),
      progress_(std::move(progress)) {}

FileReader::~FileReader() {
  if (fd_ >= 0) ::close(fd_);
}

bool FileReader::Fill(size_t n) {
  if (end_ - pos_ >= n) return true;
  if (n > capacity_) return false;
  // Move the unread tail to the front, then read until n bytes are there.
  const size_t tail = end_ - pos_;
  if (pos_ > 0 && tail > 0) std::memmove(buffer_.get(), buffer_.get() + pos_, tail);
  buffer_offset_ += pos_;
  pos_ = 0;
  end_ = tail;
  while (end_ < n) {
    const ssize_t got = ::read(fd_, buffer_.get() + end_, capacity_ - end_);
    if (got < 0) {
      if (errno == EINTR) continue;
      read_error_ = std::strerror(errno);
      return false;
    }
    if (got == 0) return false;
    end_ += static_cast<size_t>(got);
  }
  return true;
}

const uint8_t* FileReader::Take(size_t n) {
  if (!Fill(n)) return nullptr;
  const uint8_t* p = buffer_.get() + pos_;
  pos_ += n;
  return p;
}

bool FileReader::Read(void* dst, size_t n) {
  auto* out = static_cast<uint8_t*>(dst);
  while (n > 0) {
    const size_t chunk = std::min(n, capacity_);
    const uint8_t* p = Take(chunk);
    if (p == nullptr) return false;
    std::memcpy(out, p, chunk);
    out += chunk;
    n -= chunk;
  }
  return true;
}

int FileReader::Peek() {
  if (!Fill(1)) return -1;
  return buffer_[pos_];
}

bool FileReader::ReadLine(std::string& line, size_t max_length) {
  line.clear();
  bool any = false;
  for (;;) {
    if (pos_ == end_ && !Fill(1)) return any;
    any = true;
    const uint8_t* begin = buffer_.get() + pos_;
    const auto* nl = static_cast<const uint8_t*>(std::memchr(begin, '\n', end_ - pos_));
    const size_t len = nl ? static_cast<size_t>(nl - begin) : end_ - pos_;
    if (line.size() + len > max_length) return false;
    line.append(reinterpret_cast<const char*>(begin), len);
    pos_ += len;
    if (nl) {
      ++pos_;
      break;
    }
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

bool FileReader::Skip(uint64_t n) { return Seek(offset() + n); }

bool FileReader::Seek(uint64_t absolute_offset) {
  if (absolute_offset > file_size_) return false;
  if (absolute_offset >= buffer_offset_ && absolute_offset <= buffer_offset_ + end_) {
    pos_ = static_cast<size_t>(absolute_offset - buffer_offset_);
    return true;
  }
  if (::lseek(fd_, static_cast<off_t>(absolute_offset), SEEK_SET) < 0) {
    read_error_ = std::strerror(errno);
    return false;
  }
  buffer_offset_ = absolute_offset;
  pos_ = end_ = 0;
  return true;
}

Error FileReader::ErrorAt(uint64_t at, std::string_view reason, ErrorCode code) const {
  std::string msg = path_ + ": byte " + std::to_string(at) + ": " + std::string(reason);
  if (!read_error_.empty()) msg += " (read error: " + read_error_ + ")";
  return MakeError(code, std::move(msg));
}

bool FileReader::ReportProgress(std::string_view stage) {
  const uint64_t at = offset();
  if (at < next_report_) return !progress_.cancelled();
  next_report_ = at + (uint64_t{1} << 16);
  return progress_.Update(stage, file_size_ ? static_cast<double>(at) / file_size_ : 1.0);
}

}  // namespace asbuilt::io
