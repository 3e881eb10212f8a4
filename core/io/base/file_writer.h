// Buffered writes that never leave a half-written file behind: data goes to
// "<path>.partial-<pid>", and Commit() flushes, fsyncs and renames it into
// place. A writer destroyed without Commit() removes its temporary file.
// OS failures (disk full, permissions) become kIoError naming the file.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "core/common/error.h"

namespace asbuilt::io {

class FileWriter {
 public:
  static Result<std::unique_ptr<FileWriter>> Create(const std::string& path,
                                                    size_t buffer_size = size_t{4} << 20);
  ~FileWriter();
  FileWriter(const FileWriter&) = delete;
  FileWriter& operator=(const FileWriter&) = delete;

  // False after the first failure; error() says what failed.
  bool Write(const void* data, size_t n);
  bool Write(std::string_view text) { return Write(text.data(), text.size()); }
  template <typename T>
  bool WritePod(const T& value) { return Write(&value, sizeof(T)); }
  uint64_t bytes_written() const { return written_ + used_; }

  // Flush, fsync, rename into place. The first error of any call so far wins.
  Status Commit();
  bool failed() const { return failed_; }
  Error error() const;

 private:
  FileWriter(std::string path, std::string temp_path, int fd, size_t buffer_size);
  bool Flush();
  bool Fail(std::string_view what);

  std::string path_;
  std::string temp_path_;
  int fd_ = -1;
  std::unique_ptr<uint8_t[]> buffer_;
  size_t capacity_ = 0;
  size_t used_ = 0;
  uint64_t written_ = 0;
  bool failed_ = false;
  bool committed_ = false;
  std::string error_;
};

}  // namespace asbuilt::io
