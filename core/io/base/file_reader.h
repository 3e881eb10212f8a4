// Buffered, streaming reads of a point-cloud file with the byte offset kept
// for error messages ("scan.ply: byte 8123: ..."), progress by bytes read and
// cancellation. Holds one fixed buffer, never a copy of the file.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "core/common/error.h"
#include "core/common/progress.h"

namespace asbuilt::io {

class FileReader {
 public:
  static constexpr size_t kDefaultBufferSize = size_t{4} << 20;

  // Opens `path`; kNotFound / kIoError name the file and the OS reason.
  static Result<std::unique_ptr<FileReader>> Open(const std::string& path,
                                                  Progress progress = {},
                                                  size_t buffer_size = kDefaultBufferSize);
  ~FileReader();
  FileReader(const FileReader&) = delete;
  FileReader& operator=(const FileReader&) = delete;

  const std::string& path() const { return path_; }
  uint64_t size() const { return file_size_; }
  uint64_t offset() const { return buffer_offset_ + pos_; }  // next byte to be read
  uint64_t remaining() const { return file_size_ - offset(); }
  bool at_end() const { return offset() >= file_size_; }

  // A pointer to the next n contiguous bytes (n <= buffer size), consumed.
  // nullptr when fewer than n bytes are left (or on a read error: see
  // read_error()).
  const uint8_t* Take(size_t n);
  // Copies the next n bytes; false when the file ends first.
  bool Read(void* dst, size_t n);
  // The next byte without consuming it; -1 at the end.
  int Peek();
  // Reads up to and excluding '\n' (a trailing '\r' is dropped). False at the
  // end of the file with nothing read, or when the line exceeds max_length.
  bool ReadLine(std::string& line, size_t max_length = size_t{1} << 20);
  bool Skip(uint64_t n);
  bool Seek(uint64_t absolute_offset);

  // "<path>: byte <offset>: <reason>" as an Error of the given code.
  Error ErrorAt(uint64_t at, std::string_view reason,
                ErrorCode code = ErrorCode::kInvalidData) const;
  // Non-empty when the OS failed a read (as opposed to the file ending).
  const std::string& read_error() const { return read_error_; }

  // Reports offset/size as the fraction of `stage`; false when cancelled.
  // Cheap enough to call per record: it only calls out every 64 KiB.
  bool ReportProgress(std::string_view stage);
  const Progress& progress() const { return progress_; }

 private:
  FileReader(std::string path, int fd, uint64_t size, size_t buffer_size, Progress progress);
  // Ensures at least n bytes are buffered (n <= capacity); false at the end.
  bool Fill(size_t n);

  std::string path_;
  int fd_ = -1;
  uint64_t file_size_ = 0;
  std::unique_ptr<uint8_t[]> buffer_;
  size_t capacity_ = 0;
  size_t pos_ = 0;   // next byte within buffer
  size_t end_ = 0;   // valid bytes in buffer
  uint64_t buffer_offset_ = 0;  // file offset of buffer_[0]
  uint64_t next_report_ = 0;
  std::string read_error_;
  Progress progress_;
};

}  // namespace asbuilt::io
