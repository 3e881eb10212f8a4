#include "core/image/image_archive.h"

#include <archive.h>
#include <archive_entry.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

#include "core/common/ascii_text.h"

namespace asbuilt::image {

namespace {

constexpr size_t kReadBlock = size_t{256} << 10;
constexpr size_t kMaxDepth = 32;
constexpr size_t kMaxComponentBytes = 255;

bool EndsWithAny(std::string_view name, std::initializer_list<std::string_view> suffixes) {
  const std::string lower = AsciiLower(name);
  for (const std::string_view s : suffixes) {
    if (lower.size() >= s.size() && lower.compare(lower.size() - s.size(), s.size(), s) == 0) return true;
  }
  return false;
}

bool IsSafeChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '_' || c == '-';
}

MemberType TypeOf(archive_entry* entry) {
  if (archive_entry_hardlink(entry) != nullptr) return MemberType::kHardlink;
  switch (archive_entry_filetype(entry)) {
    case AE_IFREG: return MemberType::kRegular;
    case AE_IFDIR: return MemberType::kDirectory;
    case AE_IFLNK: return MemberType::kSymlink;
    default: return MemberType::kOther;
  }
}

std::string_view TypeName(MemberType type) {
  switch (type) {
    case MemberType::kRegular: return "regular file";
    case MemberType::kDirectory: return "directory";
    case MemberType::kSymlink: return "symbolic link";
    case MemberType::kHardlink: return "hard link";
    case MemberType::kOther: break;
  }
  return "device, fifo or socket";
}

// Closes a file descriptor and, unless released, removes the file.
class PartialFile {
 public:
  PartialFile(int fd, std::filesystem::path path) : fd_(fd), path_(std::move(path)) {}
  ~PartialFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!kept_) ::unlink(path_.c_str());
  }
  PartialFile(const PartialFile&) = delete;
  PartialFile& operator=(const PartialFile&) = delete;
  int fd() const { return fd_; }
  Status Close() {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) return MakeError(ErrorCode::kIoError, path_.string() + ": close: " + std::strerror(errno));
    kept_ = true;
    return Status::Ok();
  }

 private:
  int fd_;
  std::filesystem::path path_;
  bool kept_ = false;
};

Status WriteAll(int fd, std::span<const uint8_t> data, const std::filesystem::path& path) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return MakeError(ErrorCode::kIoError, path.string() + ": write: " + std::strerror(errno));
    data = data.subspan(static_cast<size_t>(n));
  }
  return Status::Ok();
}

// Creates the directories of `relative` below `root`, refusing to pass
// through anything that is not a real directory (a link planted there).
std::optional<std::string> MakeParents(const std::filesystem::path& root, const std::filesystem::path& relative) {
  std::filesystem::path dir = root;
  for (const auto& component : relative.parent_path()) {
    dir /= component;
    std::error_code ec;
    const auto status = std::filesystem::symlink_status(dir, ec);
    if (!ec && std::filesystem::exists(status)) {
      if (!std::filesystem::is_directory(status)) return "a non-directory is in the way at " + dir.string();
      continue;
    }
    if (!std::filesystem::create_directory(dir, ec) && ec) return "cannot create " + dir.string() + ": " + ec.message();
  }
  return std::nullopt;
}

}  // namespace

struct ArchiveReader::Impl {
  archive* handle = nullptr;
  uint64_t file_size = 0;
  ~Impl() {
    if (handle != nullptr) archive_read_free(handle);
  }
};

std::string_view ArchiveFormatName(ArchiveFormat format) {
  switch (format) {
    case ArchiveFormat::kTar: return "tar";
    case ArchiveFormat::kTarGz: return "tgz";
    case ArchiveFormat::kZip: break;
  }
  return "zip";
}

ArchiveReader::ArchiveReader(std::unique_ptr<Impl> impl, std::filesystem::path path, Progress progress)
    : impl_(std::move(impl)), path_(std::move(path)), progress_(std::move(progress)) {}

ArchiveReader::~ArchiveReader() = default;

Result<std::unique_ptr<ArchiveReader>> ArchiveReader::Open(const std::filesystem::path& archive,
                                                           Progress progress) {
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(archive, ec);
  if (ec) {
    const ErrorCode code = ec == std::errc::no_such_file_or_directory ? ErrorCode::kNotFound
                                                                     : ErrorCode::kIoError;
    return MakeError(code, archive.string() + ": cannot open: " + ec.message());
  }
  auto impl = std::make_unique<Impl>();
  impl->file_size = size;
  impl->handle = archive_read_new();
  if (impl->handle == nullptr) return MakeError(ErrorCode::kResourceExhausted, "libarchive: out of memory");
  // Only what an image set may be: tar (ustar/pax/GNU), gzip over it, zip;
  // "empty" so a zero-byte file reads as an archive without members.
  archive_read_support_filter_gzip(impl->handle);
  archive_read_support_format_tar(impl->handle);
  archive_read_support_format_zip(impl->handle);
  archive_read_support_format_empty(impl->handle);
  if (archive_read_open_filename(impl->handle, archive.c_str(), kReadBlock) != ARCHIVE_OK) {
    const char* why = archive_error_string(impl->handle);
    const int err = archive_errno(impl->handle);
    const ErrorCode code = err == ENOENT ? ErrorCode::kNotFound
                           : (err == EACCES || err == EIO) ? ErrorCode::kIoError
                                                           : ErrorCode::kInvalidData;
    return MakeError(code, archive.string() + ": byte 0: not a tar, tar.gz or zip archive (" +
                               (why != nullptr ? why : "unrecognised") + ")");
  }
  return std::unique_ptr<ArchiveReader>(new ArchiveReader(std::move(impl), archive, std::move(progress)));
}

Error ArchiveReader::ArchiveError(std::string_view what) const {
  const char* why = archive_error_string(impl_->handle);
  const auto at = static_cast<uint64_t>(std::max<la_int64_t>(0, archive_filter_bytes(impl_->handle, -1)));
  std::string message = path_.string() + ": near byte " + std::to_string(at) + ": ";
  message += what;
  message += ": ";
  message += why != nullptr ? why : "corrupt or truncated archive";
  return MakeError(ErrorCode::kInvalidData, std::move(message));
}

ArchiveFormat ArchiveReader::format() const {
  if ((archive_format(impl_->handle) & ARCHIVE_FORMAT_BASE_MASK) == ARCHIVE_FORMAT_ZIP) {
    return ArchiveFormat::kZip;
  }
  return archive_filter_code(impl_->handle, 0) == ARCHIVE_FILTER_GZIP ? ArchiveFormat::kTarGz
                                                                       : ArchiveFormat::kTar;
}

Result<bool> ArchiveReader::Next() {
  const std::string previous = member_.name;
  archive_entry* entry = nullptr;
  const int rc = archive_read_next_header(impl_->handle, &entry);
  if (rc == ARCHIVE_EOF) return false;
  if (rc < ARCHIVE_WARN) {
    return ArchiveError(previous.empty() ? std::string("first member header")
                                         : "member header after '" + previous + "'");
  }
  const char* name = archive_entry_pathname(entry);
  if (name == nullptr) name = archive_entry_pathname_utf8(entry);
  member_.name = name != nullptr ? name : "";
  member_.size_known = archive_entry_size_is_set(entry) != 0;
  member_.size = member_.size_known ? static_cast<uint64_t>(std::max<la_int64_t>(0, archive_entry_size(entry))) : 0;
  member_.type = TypeOf(entry);
  data_read_ = false;
  const auto at = static_cast<double>(std::max<la_int64_t>(0, archive_filter_bytes(impl_->handle, -1)));
  if (!progress_.Update("read archive", impl_->file_size > 0 ? std::min(1.0, at / impl_->file_size) : 1.0)) {
    return MakeError(ErrorCode::kCancelled, "cancelled");
  }
  return true;
}

Status ArchiveReader::ReadData(const std::function<Status(std::span<const uint8_t>)>& sink,
                               uint64_t max_bytes) {
  const std::string where = "member '" + member_.name + "'";
  if (data_read_) return MakeError(ErrorCode::kInternal, path_.string() + ": " + where + " was already read");
  data_read_ = true;
  if (member_.size_known && member_.size > max_bytes) {
    return MakeError(ErrorCode::kResourceExhausted,
                     path_.string() + ": " + where + ": " + std::to_string(member_.size) +
                         " bytes, more than the limit of " + std::to_string(max_bytes));
  }
  std::vector<uint8_t> buffer(kReadBlock);
  uint64_t total = 0;
  while (true) {
    const la_ssize_t n = archive_read_data(impl_->handle, buffer.data(), buffer.size());
    if (n == 0) break;
    if (n < 0) return ArchiveError(where);
    total += static_cast<uint64_t>(n);
    if (total > max_bytes) {
      return MakeError(ErrorCode::kResourceExhausted, path_.string() + ": " + where +
                                                          ": more than the limit of " +
                                                          std::to_string(max_bytes) + " bytes");
    }
    if (Status s = sink(std::span<const uint8_t>(buffer.data(), static_cast<size_t>(n))); !s.ok()) return s;
  }
  if (member_.size_known && total != member_.size) {
    return MakeError(ErrorCode::kInvalidData, path_.string() + ": " + where + ": holds " +
                                                  std::to_string(total) + " bytes, its header says " +
                                                  std::to_string(member_.size));
  }
  return Status::Ok();
}

Result<std::vector<uint8_t>> ArchiveReader::ReadAll(uint64_t max_bytes) {
  std::vector<uint8_t> out;
  if (member_.size_known && member_.size <= max_bytes) out.reserve(member_.size);
  Status s = ReadData([&](std::span<const uint8_t> piece) {
    out.insert(out.end(), piece.begin(), piece.end());
    return Status::Ok();
  }, max_bytes);
  if (!s.ok()) return s.error();
  return out;
}

Result<std::vector<ArchiveMember>> ListArchive(const std::filesystem::path& archive) {
  auto reader = ArchiveReader::Open(archive);
  if (!reader.ok()) return reader.error();
  std::vector<ArchiveMember> members;
  while (true) {
    auto more = (*reader)->Next();
    if (!more.ok()) return more.error();
    if (!*more) return members;
    members.push_back((*reader)->member());
  }
}

Result<std::vector<uint8_t>> ReadArchiveMember(const std::filesystem::path& archive, std::string_view name,
                                               uint64_t max_bytes) {
  auto reader = ArchiveReader::Open(archive);
  if (!reader.ok()) return reader.error();
  while (true) {
    auto more = (*reader)->Next();
    if (!more.ok()) return more.error();
    if (!*more) break;
    if ((*reader)->member().regular() && (*reader)->member().name == name) return (*reader)->ReadAll(max_bytes);
  }
  return MakeError(ErrorCode::kNotFound,
                   archive.string() + ": no regular member named '" + std::string(name) + "'");
}

bool IsImageName(std::string_view name) {
  return EndsWithAny(name, {".jpg", ".jpeg", ".png", ".tif", ".tiff"});
}

bool IsJpegName(std::string_view name) { return EndsWithAny(name, {".jpg", ".jpeg"}); }

std::optional<std::filesystem::path> SafeMemberPath(std::string_view member_name) {
  std::string name(member_name);
  for (char& c : name) {
    if (c == '\\') c = '/';
  }
  // A Windows drive prefix ("C:/photos/a.jpg") is as absolute as "/".
  if (name.size() >= 2 && name[1] == ':' &&
      ((name[0] >= 'A' && name[0] <= 'Z') || (name[0] >= 'a' && name[0] <= 'z'))) {
    name.erase(0, 2);
  }
  std::filesystem::path out;
  size_t depth = 0;
  size_t pos = 0;
  while (pos <= name.size()) {
    const size_t end = std::min(name.find('/', pos), name.size());
    std::string component = name.substr(pos, end - pos);
    pos = end + 1;
    if (component.empty() || component == ".") continue;
    if (component == "..") return std::nullopt;
    if (component[0] == '.' || component == "__MACOSX") return std::nullopt;
    if (component.size() > kMaxComponentBytes || ++depth > kMaxDepth) return std::nullopt;
    for (char& c : component) {
      if (!IsSafeChar(c)) c = '_';
    }
    out /= component;
  }
  if (out.empty()) return std::nullopt;
  return out;
}

Result<ExtractReport> ExtractImages(const std::filesystem::path& archive, const std::filesystem::path& out_dir,
                                    const ExtractOptions& options, const Progress& progress) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) return MakeError(ErrorCode::kIoError, out_dir.string() + ": cannot create: " + ec.message());
  auto opened = ArchiveReader::Open(archive, progress);
  if (!opened.ok()) return opened.error();
  ArchiveReader& reader = **opened;
  ExtractReport report;
  uint64_t total = 0;
  while (true) {
    auto more = reader.Next();
    if (!more.ok()) return more.error();
    if (!*more) break;
    const ArchiveMember& member = reader.member();
    if (member.type == MemberType::kDirectory || !IsImageName(member.name)) continue;
    if (!member.regular()) {
      report.skipped.push_back(member.name + ": a " + std::string(TypeName(member.type)) + ", not a regular file");
      continue;
    }
    const auto relative = SafeMemberPath(member.name);
    if (!relative) {
      report.skipped.push_back(member.name + ": unsafe or hidden name");
      continue;
    }
    if (auto blocked = MakeParents(out_dir, *relative)) {
      report.skipped.push_back(member.name + ": " + *blocked);
      continue;
    }
    const std::filesystem::path target = out_dir / *relative;
    // O_EXCL | O_NOFOLLOW: never replace an earlier member or follow a link.
    const int fd = ::open(target.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) {
      if (errno == EEXIST || errno == ELOOP) {
        report.skipped.push_back(member.name + ": another member already wrote " + relative->string());
        continue;
      }
      return MakeError(ErrorCode::kIoError, target.string() + ": cannot create: " + std::strerror(errno));
    }
    PartialFile file(fd, target);
    uint64_t written = 0;
    const uint64_t budget = std::min(options.max_member_bytes, options.max_total_bytes - std::min(total, options.max_total_bytes));
    Status s = reader.ReadData([&](std::span<const uint8_t> piece) {
      written += piece.size();
      return WriteAll(file.fd(), piece, target);
    }, budget);
    if (!s.ok()) return s.error();
    if (Status c = file.Close(); !c.ok()) return c.error();
    total += written;
    report.images.push_back({member.name, target, written});
  }
  return report;
}

}  // namespace asbuilt::image
