#include "server/storage/blob_store.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <system_error>

namespace asbuilt::storage {
namespace {

constexpr size_t kWriteBuffer = size_t{1} << 20;
// Free space is re-checked each time a writer has grown by this much, so a
// long artifact write stops before the disk is full rather than after.
constexpr uint64_t kSpaceCheckInterval = uint64_t{64} << 20;

Status CheckHash(std::string_view sha256) {
  if (!IsSha256Hex(sha256)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "sha256: not 64 lowercase hex digits (" + std::to_string(sha256.size()) + " bytes)");
  }
  return Status::Ok();
}

}  // namespace

Result<size_t> BlobReader::ReadAt(uint64_t offset, void* buffer, size_t n) const {
  if (offset >= info_.size) return size_t{0};
  const uint64_t left = info_.size - offset;
  if (n > left) n = static_cast<size_t>(left);
  if (auto st = PreadExact(fd_.get(), buffer, n, offset, path_); !st.ok()) return st.error();
  return n;
}

BlobWriter::BlobWriter(BlobStore* store, UniqueFd fd, std::filesystem::path temp_path)
    : store_(store), fd_(std::move(fd)), temp_path_(std::move(temp_path)), next_space_check_(kSpaceCheckInterval) {
  buffer_.reserve(kWriteBuffer);
}

BlobWriter::~BlobWriter() {
  if (!done_) ::unlink(temp_path_.c_str());
}

Status BlobWriter::Flush() {
  if (buffer_.empty()) return Status::Ok();
  auto st = WriteAll(fd_.get(), buffer_.data(), buffer_.size(), temp_path_);
  buffer_.clear();
  return st;
}

Status BlobWriter::Write(const void* data, size_t n) {
  if (!failure_.ok()) return failure_;
  if (done_) return MakeError(ErrorCode::kInternal, "blob writer: write after commit");
  hasher_.Update(data, n);
  written_ += n;
  if (written_ >= next_space_check_) {
    next_space_check_ = written_ + kSpaceCheckInterval;
    if (auto st = store_->dir_.CheckFreeSpace(kSpaceCheckInterval, "blob write"); !st.ok()) {
      return failure_ = st;
    }
  }
  const char* p = static_cast<const char*>(data);
  if (buffer_.size() + n > kWriteBuffer) {
    if (auto st = Flush(); !st.ok()) return failure_ = st;
  }
  if (n >= kWriteBuffer) {
    if (auto st = WriteAll(fd_.get(), p, n, temp_path_); !st.ok()) return failure_ = st;
    return Status::Ok();
  }
  buffer_.insert(buffer_.end(), p, p + n);
  return Status::Ok();
}

Result<BlobInfo> BlobWriter::Commit() {
  if (!failure_.ok()) return failure_.error();
  if (done_) return MakeError(ErrorCode::kInternal, "blob writer: committed twice");
  if (auto st = Flush(); !st.ok()) return (failure_ = st).error();
  auto installed = store_->Install(temp_path_, fd_.get(), BlobInfo{hasher_.FinishHex(), written_});
  // Install renamed or removed the temporary either way, unless it failed early.
  done_ = installed.ok();
  return installed;
}

Result<std::unique_ptr<BlobWriter>> BlobStore::NewWriter(uint64_t size_hint) {
  if (auto st = dir_.CheckFreeSpace(size_hint, "blob write"); !st.ok()) return st.error();
  std::string templ = (dir_.tmp_dir() / "blob-XXXXXX").string();
  const int fd = ::mkostemp(templ.data(), O_CLOEXEC);
  if (fd < 0) return ErrnoError(errno, templ, "cannot create temporary blob");
  return std::unique_ptr<BlobWriter>(new BlobWriter(this, UniqueFd(fd), templ));
}

Result<BlobInfo> BlobStore::PutBytes(std::string_view bytes) {
  auto writer = NewWriter(bytes.size());
  if (!writer.ok()) return writer.error();
  if (auto st = (*writer)->Write(bytes); !st.ok()) return st.error();
  return (*writer)->Commit();
}

Result<BlobInfo> BlobStore::PutFile(const std::filesystem::path& source) {
  auto in = OpenFile(source, O_RDONLY);
  if (!in.ok()) return in.error();
  auto size = FileSize(in->get(), source);
  if (!size.ok()) return size.error();
  auto writer = NewWriter(*size);
  if (!writer.ok()) return writer.error();
  std::vector<char> buffer(kWriteBuffer);
  while (true) {
    const ssize_t n = ::read(in->get(), buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return ErrnoError(errno, source, "read failed");
    if (n == 0) break;
    if (auto st = (*writer)->Write(buffer.data(), static_cast<size_t>(n)); !st.ok()) return st.error();
  }
  return (*writer)->Commit();
}

Result<BlobInfo> BlobStore::AdoptFile(const std::filesystem::path& file, const FileDigest& digest) {
  if (auto st = CheckHash(digest.sha256); !st.ok()) return st.error();
  auto fd = OpenFile(file, O_RDONLY);
  if (!fd.ok()) return fd.error();
  auto size = FileSize(fd->get(), file);
  if (!size.ok()) return size.error();
  if (*size != digest.size) {
    return MakeError(ErrorCode::kInternal, file.string() + ": is " + std::to_string(*size) +
                                               " bytes, its digest says " + std::to_string(digest.size));
  }
  return Install(file, fd->get(), BlobInfo{digest.sha256, digest.size});
}

Result<BlobInfo> BlobStore::Install(const std::filesystem::path& temp, int fd, BlobInfo info) {
  // The data must be on disk before the name is: otherwise a power cut could
  // leave a complete-looking name over missing blocks.
  if (auto st = SyncFile(fd, temp); !st.ok()) return st.error();
  if (::fchmod(fd, 0400) != 0) return ErrnoError(errno, temp, "fchmod 0400 failed");
  const auto target = PathFor(info.sha256);
  const auto shard = target.parent_path();
  struct stat st {};
  if (::stat(shard.c_str(), &st) != 0) {
    if (auto made = EnsurePrivateDirectory(shard); !made.ok()) return made.error();
    if (auto synced = SyncDirectory(dir_.blobs_dir()); !synced.ok()) return synced.error();
  }
  if (::stat(target.c_str(), &st) == 0 && static_cast<uint64_t>(st.st_size) == info.size) {
    ::unlink(temp.c_str());  // same content already stored: keep the one copy
    return info;
  }
  if (auto renamed = DurableRename(temp, target); !renamed.ok()) return renamed.error();
  return info;
}

std::filesystem::path BlobStore::PathFor(std::string_view sha256) const {
  return dir_.blobs_dir() / std::string(sha256.substr(0, 2)) / std::string(sha256.substr(2));
}

Result<BlobReader> BlobStore::Open(std::string_view sha256) const {
  if (auto st = CheckHash(sha256); !st.ok()) return st.error();
  const auto path = PathFor(sha256);
  auto fd = OpenFile(path, O_RDONLY);
  if (!fd.ok()) {
    if (fd.error().code == ErrorCode::kNotFound) {
      return MakeError(ErrorCode::kNotFound, "blob " + std::string(sha256) + " is not in the store");
    }
    return fd.error();
  }
  auto size = FileSize(fd->get(), path);
  if (!size.ok()) return size.error();
  return BlobReader(std::move(fd.value()), BlobInfo{std::string(sha256), *size}, path);
}

bool BlobStore::Exists(std::string_view sha256) const {
  if (!IsSha256Hex(sha256)) return false;
  struct stat st {};
  return ::stat(PathFor(sha256).c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

Result<std::filesystem::path> BlobStore::Path(std::string_view sha256) const {
  if (auto st = CheckHash(sha256); !st.ok()) return st.error();
  if (!Exists(sha256)) return MakeError(ErrorCode::kNotFound, "blob " + std::string(sha256) + " is not stored");
  return PathFor(sha256);
}

Status BlobStore::Verify(std::string_view sha256) const {
  if (auto st = CheckHash(sha256); !st.ok()) return st;
  auto digest = Sha256File(PathFor(sha256));
  if (!digest.ok()) {
    if (digest.error().code == ErrorCode::kNotFound) {
      return MakeError(ErrorCode::kNotFound, "blob " + std::string(sha256) + " is not in the store");
    }
    return digest.error();
  }
  if (digest->sha256 != sha256) {
    return MakeError(ErrorCode::kInvalidData, "blob " + std::string(sha256) + " is corrupt: its content (" +
                                                  std::to_string(digest->size) + " bytes) hashes to " +
                                                  digest->sha256);
  }
  return Status::Ok();
}

Status BlobStore::Remove(std::string_view sha256) {
  if (auto st = CheckHash(sha256); !st.ok()) return st;
  const auto path = PathFor(sha256);
  if (::unlink(path.c_str()) != 0) {
    if (errno == ENOENT) return MakeError(ErrorCode::kNotFound, "blob " + std::string(sha256) + " is not in the store");
    return ErrnoError(errno, path, "cannot remove blob");
  }
  return SyncDirectory(path.parent_path());
}

Result<std::vector<BlobInfo>> BlobStore::List() const {
  std::vector<BlobInfo> blobs;
  std::error_code ec;
  for (const auto& shard : std::filesystem::directory_iterator(dir_.blobs_dir(), ec)) {
    const std::string prefix = shard.path().filename().string();
    std::error_code kind;
    if (prefix.size() != 2 || !shard.is_directory(kind)) continue;
    std::error_code inner;
    for (const auto& entry : std::filesystem::directory_iterator(shard.path(), inner)) {
      const std::string sha = prefix + entry.path().filename().string();
      std::error_code size_error;
      const auto size = entry.file_size(size_error);
      if (!IsSha256Hex(sha) || size_error) continue;  // not ours, or removed meanwhile
      blobs.push_back(BlobInfo{sha, static_cast<uint64_t>(size)});
    }
    if (inner) return MakeError(ErrorCode::kIoError, shard.path().string() + ": cannot list: " + inner.message());
  }
  if (ec) return MakeError(ErrorCode::kIoError, dir_.blobs_dir().string() + ": cannot list: " + ec.message());
  return blobs;
}

}  // namespace asbuilt::storage
