#include "server/storage/upload_staging.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>
#include <sstream>
#include <system_error>

#include "server/storage/safe_names.h"

namespace asbuilt::storage {
namespace {

constexpr std::string_view kMetaMagic = "asbuilt-upload 1";

struct UploadMeta {
  uint64_t expected_size = 0;
  std::string expected_sha256;
  std::string finished_sha256;  // set just before the data moves to the blob store
};

std::string FormatMeta(const UploadMeta& meta) {
  std::string text(kMetaMagic);
  text += "\nexpected_size=" + std::to_string(meta.expected_size);
  text += "\nexpected_sha256=" + meta.expected_sha256;
  text += "\nfinished_sha256=" + meta.finished_sha256 + "\n";
  return text;
}

Result<UploadMeta> ParseMeta(const std::string& text, const std::filesystem::path& path) {
  const auto corrupt = [&](const std::string& why) {
    return MakeError(ErrorCode::kInvalidData, path.string() + ": corrupt upload record: " + why);
  };
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != kMetaMagic) return corrupt("bad first line");
  UploadMeta meta;
  bool have_size = false;
  while (std::getline(in, line)) {
    const size_t eq = line.find('=');
    if (eq == std::string::npos) return corrupt("line without '='");
    const std::string key = line.substr(0, eq);
    const std::string value = line.substr(eq + 1);
    if (key == "expected_size") {
      if (value.empty() || value.size() > 20 || value.find_first_not_of("0123456789") != std::string::npos) {
        return corrupt("bad expected_size");
      }
      meta.expected_size = std::stoull(value);
      have_size = true;
    } else if (key == "expected_sha256" || key == "finished_sha256") {
      if (!value.empty() && !IsSha256Hex(value)) return corrupt("bad " + key);
      (key == "expected_sha256" ? meta.expected_sha256 : meta.finished_sha256) = value;
    } else {
      return corrupt("unknown key " + key);
    }
  }
  if (!have_size) return corrupt("no expected_size");
  return meta;
}

// Atomic replace: write a temporary beside it, fsync, rename, fsync the directory.
Status WriteFileDurably(const std::filesystem::path& path, const std::string& text) {
  const auto temp = path.parent_path() / (path.filename().string() + ".tmp");
  auto fd = OpenFile(temp, O_WRONLY | O_CREAT | O_TRUNC, 0600);
  if (!fd.ok()) return fd.error();
  if (auto st = WriteAll(fd->get(), text.data(), text.size(), temp); !st.ok()) return st;
  if (auto st = SyncFile(fd->get(), temp); !st.ok()) return st;
  return DurableRename(temp, path);
}

Result<std::string> ReadSmallFile(const std::filesystem::path& path) {
  auto fd = OpenFile(path, O_RDONLY);
  if (!fd.ok()) return fd.error();
  std::string text;
  char buffer[4096];
  while (true) {
    const ssize_t n = ::read(fd->get(), buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return ErrnoError(errno, path, "read failed");
    if (n == 0) break;
    text.append(buffer, static_cast<size_t>(n));
    if (text.size() > 65536) return MakeError(ErrorCode::kInvalidData, path.string() + ": too large");
  }
  return text;
}

Error NoSuchUpload(std::string_view id) {
  return MakeError(ErrorCode::kNotFound,
                   "upload " + std::string(id) + " does not exist (never begun, finished or aborted)");
}

// The .part file, opened and exclusively locked, so appends, Finish and
// Abort of one upload never interleave (across threads and processes).
struct LockedPart {
  UniqueFd fd;
  uint64_t length = 0;
};

Result<LockedPart> LockPart(const std::filesystem::path& path, std::string_view id) {
  auto fd = OpenFile(path, O_RDWR);
  if (!fd.ok()) {
    if (fd.error().code == ErrorCode::kNotFound) return NoSuchUpload(id);
    return fd.error();
  }
  while (::flock(fd->get(), LOCK_EX) != 0) {
    if (errno != EINTR) return ErrnoError(errno, path, "flock failed");
  }
  // While we waited, Finish may have moved this inode into the blob store or
  // Abort may have unlinked it: writing through our fd would corrupt a blob.
  struct stat held {}, named {};
  if (::fstat(fd->get(), &held) != 0) return ErrnoError(errno, path, "fstat failed");
  if (::stat(path.c_str(), &named) != 0 || named.st_ino != held.st_ino || named.st_dev != held.st_dev) {
    return NoSuchUpload(id);
  }
  return LockedPart{std::move(fd.value()), static_cast<uint64_t>(held.st_size)};
}

}  // namespace

std::filesystem::path UploadStaging::MetaPath(std::string_view id) const {
  return dir_.uploads_dir() / (std::string(id) + ".meta");
}

std::filesystem::path UploadStaging::PartPath(std::string_view id) const {
  return dir_.uploads_dir() / (std::string(id) + ".part");
}

Status UploadStaging::Begin(std::string_view upload_id, uint64_t expected_size, std::string_view expected_sha256) {
  if (auto st = ValidateId(upload_id, IdKind::kUpload, "upload_id"); !st.ok()) return st;
  if (!expected_sha256.empty() && !IsSha256Hex(expected_sha256)) {
    return MakeError(ErrorCode::kInvalidArgument, "sha256: not 64 lowercase hex digits");
  }
  if (expected_size > limits_.max_upload_bytes) {
    return MakeError(ErrorCode::kResourceExhausted,
                     "size: " + std::to_string(expected_size) + " bytes is over the upload limit of " +
                         std::to_string(limits_.max_upload_bytes));
  }
  if (auto st = dir_.CheckFreeSpace(expected_size, "upload " + std::string(upload_id)); !st.ok()) return st;
  struct stat st {};
  if (::stat(MetaPath(upload_id).c_str(), &st) == 0) {
    return MakeError(ErrorCode::kAlreadyExists, "upload " + std::string(upload_id) + " already exists");
  }
  // A .part without .meta is the remains of an Abort cut short: discard it.
  ::unlink(PartPath(upload_id).c_str());
  auto part = OpenFile(PartPath(upload_id), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (!part.ok()) return part.error();
  if (auto synced = SyncFile(part->get(), PartPath(upload_id)); !synced.ok()) return synced;
  // The .meta appears last: its presence is what makes the upload exist.
  return WriteFileDurably(MetaPath(upload_id),
                          FormatMeta(UploadMeta{expected_size, std::string(expected_sha256), ""}));
}

Result<uint64_t> UploadStaging::Append(std::string_view upload_id, uint64_t offset, std::string_view bytes) {
  if (auto st = ValidateId(upload_id, IdKind::kUpload, "upload_id"); !st.ok()) return st.error();
  const auto part_path = PartPath(upload_id);
  auto part = LockPart(part_path, upload_id);
  if (!part.ok()) return part.error();
  auto meta_text = ReadSmallFile(MetaPath(upload_id));
  if (!meta_text.ok()) return meta_text.error().code == ErrorCode::kNotFound ? NoSuchUpload(upload_id) : meta_text.error();
  auto meta = ParseMeta(*meta_text, MetaPath(upload_id));
  if (!meta.ok()) return meta.error();

  const uint64_t acknowledged = part->length;
  const std::string who = "upload " + std::string(upload_id);
  if (offset > acknowledged) {
    return MakeError(ErrorCode::kFailedPrecondition, who + ": chunk at offset " + std::to_string(offset) +
                                                         " leaves a gap; the next expected offset is " +
                                                         std::to_string(acknowledged));
  }
  const uint64_t end = offset + bytes.size();
  if (end > meta->expected_size) {
    return MakeError(ErrorCode::kResourceExhausted,
                     who + ": chunk ends at byte " + std::to_string(end) + ", beyond the declared size of " +
                         std::to_string(meta->expected_size));
  }
  // A retried chunk: the part already received must be byte-identical.
  const uint64_t overlap_end = std::min(end, acknowledged);
  if (offset < overlap_end) {
    const size_t overlap = static_cast<size_t>(overlap_end - offset);
    std::string existing(overlap, '\0');
    if (auto st = PreadExact(part->fd.get(), existing.data(), overlap, offset, part_path); !st.ok()) return st.error();
    if (std::memcmp(existing.data(), bytes.data(), overlap) != 0) {
      return MakeError(ErrorCode::kFailedPrecondition,
                       who + ": chunk at offset " + std::to_string(offset) +
                           " differs from the bytes already received; the next expected offset is " +
                           std::to_string(acknowledged));
    }
  }
  if (end <= acknowledged) return acknowledged;

  const std::string_view tail = bytes.substr(static_cast<size_t>(acknowledged - offset));
  if (auto st = dir_.CheckFreeSpace(tail.size(), who); !st.ok()) return st.error();
  auto written = PwriteAll(part->fd.get(), tail.data(), tail.size(), acknowledged, part_path);
  if (written.ok() && ::fdatasync(part->fd.get()) != 0) written = ErrnoError(errno, part_path, "fdatasync failed");
  if (!written.ok()) {
    // Keep "length == acknowledged": drop whatever part of the tail got in.
    if (::ftruncate(part->fd.get(), static_cast<off_t>(acknowledged)) == 0) ::fdatasync(part->fd.get());
    return written.error();
  }
  return end;
}

Result<StagedUpload> UploadStaging::Get(std::string_view upload_id) const {
  if (auto st = ValidateId(upload_id, IdKind::kUpload, "upload_id"); !st.ok()) return st.error();
  auto meta_text = ReadSmallFile(MetaPath(upload_id));
  if (!meta_text.ok()) return meta_text.error().code == ErrorCode::kNotFound ? NoSuchUpload(upload_id) : meta_text.error();
  auto meta = ParseMeta(*meta_text, MetaPath(upload_id));
  if (!meta.ok()) return meta.error();
  StagedUpload upload{std::string(upload_id), meta->expected_size, meta->expected_sha256, 0};
  struct stat st {};
  if (::stat(PartPath(upload_id).c_str(), &st) == 0) upload.acknowledged = static_cast<uint64_t>(st.st_size);
  return upload;
}

Result<BlobInfo> UploadStaging::Finish(std::string_view upload_id) {
  if (auto st = ValidateId(upload_id, IdKind::kUpload, "upload_id"); !st.ok()) return st.error();
  const auto meta_path = MetaPath(upload_id);
  const auto part_path = PartPath(upload_id);
  auto meta_text = ReadSmallFile(meta_path);
  if (!meta_text.ok()) return meta_text.error().code == ErrorCode::kNotFound ? NoSuchUpload(upload_id) : meta_text.error();
  auto meta = ParseMeta(*meta_text, meta_path);
  if (!meta.ok()) return meta.error();
  const std::string who = "upload " + std::string(upload_id);

  auto part = LockPart(part_path, upload_id);
  if (!part.ok()) {
    // A previous Finish moved the data and died before forgetting the upload.
    if (part.error().code == ErrorCode::kNotFound && !meta->finished_sha256.empty() &&
        blobs_.Exists(meta->finished_sha256)) {
      auto blob = blobs_.Open(meta->finished_sha256);
      if (!blob.ok()) return blob.error();
      ::unlink(meta_path.c_str());
      if (auto st = SyncDirectory(dir_.uploads_dir()); !st.ok()) return st.error();
      return blob->info();
    }
    return part.error();
  }
  if (part->length != meta->expected_size) {
    return MakeError(ErrorCode::kFailedPrecondition,
                     who + ": has " + std::to_string(part->length) + " of " + std::to_string(meta->expected_size) +
                         " bytes; send the rest from offset " + std::to_string(part->length));
  }
  auto digest = Sha256File(part_path);
  if (!digest.ok()) return digest.error();
  if (digest->size != meta->expected_size) {
    return MakeError(ErrorCode::kInternal, who + ": changed size while being hashed");
  }
  if (!meta->expected_sha256.empty() && digest->sha256 != meta->expected_sha256) {
    return MakeError(ErrorCode::kInvalidData, who + ": the received bytes hash to " + digest->sha256 +
                                                  ", the client declared " + meta->expected_sha256 +
                                                  "; abort and upload again");
  }
  meta->finished_sha256 = digest->sha256;
  if (auto st = WriteFileDurably(meta_path, FormatMeta(*meta)); !st.ok()) return st.error();
  auto blob = blobs_.AdoptFile(part_path, *digest);
  if (!blob.ok()) return blob.error();
  ::unlink(meta_path.c_str());
  if (auto st = SyncDirectory(dir_.uploads_dir()); !st.ok()) return st.error();
  return blob;
}

Status UploadStaging::Abort(std::string_view upload_id) {
  if (auto st = ValidateId(upload_id, IdKind::kUpload, "upload_id"); !st.ok()) return st;
  // The .meta goes first: from then on the upload does not exist.
  const bool had_meta = ::unlink(MetaPath(upload_id).c_str()) == 0;
  const bool had_part = ::unlink(PartPath(upload_id).c_str()) == 0;
  if (!had_meta && !had_part) return NoSuchUpload(upload_id);
  return SyncDirectory(dir_.uploads_dir());
}

Result<std::vector<std::string>> UploadStaging::List() const {
  std::vector<std::string> ids;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir_.uploads_dir(), ec)) {
    const auto& path = entry.path();
    if (path.extension() != ".meta") continue;
    const std::string id = path.stem().string();
    if (ValidateId(id, IdKind::kUpload, "upload_id").ok()) ids.push_back(id);
  }
  if (ec) return MakeError(ErrorCode::kIoError, dir_.uploads_dir().string() + ": cannot list: " + ec.message());
  return ids;
}

}  // namespace asbuilt::storage
