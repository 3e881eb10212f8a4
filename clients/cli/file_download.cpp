#include "clients/cli/file_download.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <thread>
#include <vector>

#include "clients/cli/client_connection.h"
#include "clients/cli/exit_codes.h"
#include "clients/cli/file_hash.h"
#include "clients/cli/local_files.h"
#include "clients/cli/retry_policy.h"
#include "server/storage/sha256.h"

namespace asbuilt::cli {
namespace {

using Clock = std::chrono::steady_clock;

grpc::Status DataLoss(std::string message) { return grpc::Status(grpc::StatusCode::DATA_LOSS, std::move(message)); }

// An open file descriptor closed on every return path.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  int get() const { return fd_; }
  int Release() { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

grpc::Status WriteAll(int fd, const std::string& data, const std::filesystem::path& path) {
  size_t written = 0;
  while (written < data.size()) {
    const ssize_t n = ::write(fd, data.data() + written, data.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return ErrnoStatus("write", path, errno);
    written += static_cast<size_t>(n);
  }
  return grpc::Status::OK;
}

// Feeds the bytes already in the .part file to the hasher, so the digest
// covers the whole file without a second pass at the end.
grpc::Status HashExisting(int fd, uint64_t length, const std::filesystem::path& path, storage::Sha256* hasher) {
  std::vector<char> buffer(1 << 20);
  uint64_t at = 0;
  while (at < length) {
    const size_t want = static_cast<size_t>(std::min<uint64_t>(buffer.size(), length - at));
    const ssize_t n = ::pread(fd, buffer.data(), want, static_cast<off_t>(at));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return ErrnoStatus("read", path, n < 0 ? errno : EIO);
    hasher->Update(buffer.data(), static_cast<size_t>(n));
    at += static_cast<uint64_t>(n);
  }
  return grpc::Status::OK;
}

void SyncDirectory(const std::filesystem::path& directory) {
  const int fd = ::open(directory.empty() ? "." : directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

bool HoldsExpectedBytes(const DownloadSpec& spec) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(spec.destination, ec)) return false;
  if (std::filesystem::file_size(spec.destination, ec) != spec.size || ec) return false;
  FileHash hash;
  return HashFile(spec.destination, ProgressMode::kNever, &hash).ok() && hash.sha256 == spec.sha256;
}

// Streams from `*at` to the end; appends to fd and the hasher.
grpc::Status ReceiveFrom(ClientConnection& connection, const ChunkStreamOpener& open, const DownloadSpec& spec,
                         int fd, const std::filesystem::path& part, storage::Sha256* hasher, uint64_t* at,
                         ProgressLine& line, uint64_t baseline, Clock::time_point started) {
  grpc::ClientContext context;
  connection.PrepareStream(&context);
  std::unique_ptr<grpc::ClientReaderInterface<v1::DataChunk>> reader = open(&context, *at);
  v1::DataChunk chunk;
  while (reader->Read(&chunk)) {
    if (chunk.offset() != *at) {
      context.TryCancel();
      reader->Finish();
      return DataLoss(fmt::format("{}: the server sent bytes from offset {}, expected {}", spec.destination.string(),
                                  chunk.offset(), *at));
    }
    if (*at + chunk.data().size() > spec.size) {
      context.TryCancel();
      reader->Finish();
      return DataLoss(fmt::format("{}: the server sent more than the {} bytes it listed", spec.destination.string(),
                                  spec.size));
    }
    if (grpc::Status status = WriteAll(fd, chunk.data(), part); !status.ok()) {
      context.TryCancel();
      reader->Finish();
      return status;
    }
    hasher->Update(chunk.data());
    *at += chunk.data().size();
    const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
    line.Show(FormatTransferLine(spec.label, *at, spec.size, baseline, elapsed));
  }
  return reader->Finish();
}

// Checks and publishes the finished .part file as the destination.
grpc::Status Publish(FileDescriptor& fd, const std::filesystem::path& part, const DownloadSpec& spec, uint64_t at,
                     storage::Sha256* hasher) {
  if (at != spec.size) {
    return DataLoss(fmt::format("{}: the server sent {} bytes, it listed {}", spec.destination.string(), at, spec.size));
  }
  const std::string digest = hasher->FinishHex();
  if (digest != spec.sha256) {
    std::filesystem::remove(part);
    return DataLoss(fmt::format("{}: checksum mismatch: the bytes received hash to sha256 {}, the server listed {}",
                                spec.destination.string(), digest, spec.sha256));
  }
  if (::fsync(fd.get()) != 0) return ErrnoStatus("fsync", part, errno);
  if (::close(fd.Release()) != 0) return ErrnoStatus("close", part, errno);
  if (::rename(part.c_str(), spec.destination.c_str()) != 0) return ErrnoStatus("rename", spec.destination, errno);
  SyncDirectory(spec.destination.parent_path());
  return grpc::Status::OK;
}

}  // namespace

std::filesystem::path PartialPathFor(const std::filesystem::path& destination) {
  return destination.parent_path() / fmt::format(".{}.part", destination.filename().string());
}

grpc::Status DownloadToFile(ClientConnection& connection, const ChunkStreamOpener& open, const DownloadSpec& spec,
                            DownloadOutcome* outcome) {
  *outcome = DownloadOutcome{};
  if (!storage::IsSha256Hex(spec.sha256)) {
    return DataLoss(fmt::format("{}: the server listed no valid sha256 ('{}')", spec.destination.string(), spec.sha256));
  }
  if (HoldsExpectedBytes(spec)) {
    outcome->already_present = true;
    return grpc::Status::OK;
  }
  const std::filesystem::path part = PartialPathFor(spec.destination);
  FileDescriptor fd(::open(part.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644));
  if (fd.get() < 0) return ErrnoStatus("open", part, errno);
  const off_t existing = ::lseek(fd.get(), 0, SEEK_END);
  if (existing < 0) return ErrnoStatus("seek", part, errno);
  uint64_t at = static_cast<uint64_t>(existing);
  if (at > spec.size) {  // not a prefix of this file: start over
    if (::ftruncate(fd.get(), 0) != 0 || ::lseek(fd.get(), 0, SEEK_SET) != 0) return ErrnoStatus("truncate", part, errno);
    at = 0;
  }
  storage::Sha256 hasher;
  if (grpc::Status status = HashExisting(fd.get(), at, part, &hasher); !status.ok()) return status;
  outcome->resumed_from = at;
  if (at > 0) spdlog::info("resuming {} at {} of {}", spec.destination.string(), FormatBytes(at), FormatBytes(spec.size));

  ProgressLine line(ProgressEnabled(spec.progress));
  const auto started = Clock::now();
  const int max_retries = spec.max_retries < 0 ? kMaxTransientRetries : spec.max_retries;
  for (int attempt = 0;; ++attempt) {
    // A .part that already holds every byte (cut off before the rename) needs no call.
    grpc::Status status = at < spec.size ? ReceiveFrom(connection, open, spec, fd.get(), part, &hasher, &at, line,
                                                       outcome->resumed_from, started)
                                         : grpc::Status::OK;
    if (status.ok()) break;
    if (!IsTransient(status) || attempt >= max_retries) {
      line.Clear();
      return status;
    }
    const auto delay = BackoffDelay(attempt);
    line.Clear();
    spdlog::warn("{} ({}); retrying in {:.1f} s", StatusCodeName(status.error_code()), status.error_message(),
                 std::chrono::duration<double>(delay).count());
    std::this_thread::sleep_for(delay);
  }
  grpc::Status published = Publish(fd, part, spec, at, &hasher);
  if (published.ok()) {
    line.Finish(FormatTransferLine(spec.label, at, spec.size, outcome->resumed_from,
                                   std::chrono::duration<double>(Clock::now() - started).count()));
  } else {
    line.Clear();
  }
  return published;
}

}  // namespace asbuilt::cli
