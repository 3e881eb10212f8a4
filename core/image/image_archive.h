// Tar (plain or gzip-compressed) and zip archives of images, read with
// libarchive as a stream: one member at a time, never the whole archive in
// memory (a zip's central directory is read by seeking). libarchive stays
// inside image_archive.cpp.
//
// Member names come from whoever made the archive: ExtractImages writes only
// regular files, under names made safe by SafeMemberPath (no absolute
// paths, no "..", no hidden or AppleDouble files, only [A-Za-z0-9._-]), and
// never follows or replaces an existing file or link.
//
// Errors: a truncated or corrupt archive is kInvalidData naming the archive,
// the member and (roughly) the byte offset in the archive file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"
#include "core/common/progress.h"

namespace asbuilt::image {

enum class ArchiveFormat { kTar, kTarGz, kZip };
std::string_view ArchiveFormatName(ArchiveFormat format);  // "tar", "tgz", "zip"

enum class MemberType { kRegular, kDirectory, kSymlink, kHardlink, kOther };

struct ArchiveMember {
  std::string name;      // as stored (may be unsafe: see SafeMemberPath)
  uint64_t size = 0;     // bytes; 0 when the archive does not say (streamed zip)
  bool size_known = false;
  MemberType type = MemberType::kOther;
  bool regular() const { return type == MemberType::kRegular; }
};

class ArchiveReader {
 public:
  // kNotFound / kIoError when the file cannot be opened; kInvalidData when
  // it is not a tar, tar.gz or zip archive.
  static Result<std::unique_ptr<ArchiveReader>> Open(const std::filesystem::path& archive,
                                                     Progress progress = {});
  ~ArchiveReader();
  ArchiveReader(const ArchiveReader&) = delete;
  ArchiveReader& operator=(const ArchiveReader&) = delete;

  // Moves to the next member (skipping the rest of the current one's data):
  // true when there is one, false at the end of the archive.
  Result<bool> Next();
  const ArchiveMember& member() const { return member_; }
  // Known after the first Next().
  ArchiveFormat format() const;

  // The current member's data in pieces, at most max_bytes in all
  // (kResourceExhausted naming the member when it is larger).
  Status ReadData(const std::function<Status(std::span<const uint8_t>)>& sink, uint64_t max_bytes);
  Result<std::vector<uint8_t>> ReadAll(uint64_t max_bytes);

  const std::filesystem::path& path() const { return path_; }

 private:
  struct Impl;
  explicit ArchiveReader(std::unique_ptr<Impl> impl, std::filesystem::path path, Progress progress);
  Error ArchiveError(std::string_view what) const;

  std::unique_ptr<Impl> impl_;
  std::filesystem::path path_;
  Progress progress_;
  ArchiveMember member_;
  bool data_read_ = false;
};

// Every member, in archive order.
Result<std::vector<ArchiveMember>> ListArchive(const std::filesystem::path& archive);

// The bytes of the first regular member named exactly `name`: kNotFound when
// there is none, kResourceExhausted above max_bytes.
Result<std::vector<uint8_t>> ReadArchiveMember(const std::filesystem::path& archive,
                                               std::string_view name, uint64_t max_bytes);

// .jpg .jpeg .png .tif .tiff, any case.
bool IsImageName(std::string_view name);
// .jpg .jpeg, any case.
bool IsJpegName(std::string_view name);

// The relative path a member may be written to, or nullopt when the name is
// unsafe or not a user file: any ".." component, empty after removing
// leading '/', drive letters and "." components, a component starting with
// '.' (hidden files, macOS "._x" AppleDouble) or named "__MACOSX", deeper
// than 32 levels or a component over 255 bytes. Backslashes count as
// separators (zips from Windows); other bytes outside [A-Za-z0-9._-] become
// '_'.
std::optional<std::filesystem::path> SafeMemberPath(std::string_view member_name);

struct ExtractOptions {
  uint64_t max_member_bytes = uint64_t{1} << 30;  // one image
  uint64_t max_total_bytes = uint64_t{64} << 30;  // all of them
};

struct ExtractedImage {
  std::string member_name;
  std::filesystem::path path;  // under the output directory
  uint64_t size = 0;
};

struct ExtractReport {
  std::vector<ExtractedImage> images;
  std::vector<std::string> skipped;  // "<member>: <reason>" for image-named members not written
};

// Writes every regular image member (IsImageName) under `out_dir` (created
// when missing) at its SafeMemberPath. Unsafe names, links, devices and
// names that collide after sanitizing are skipped and listed; limits give
// kResourceExhausted; disk errors kIoError. A partly written file is removed.
Result<ExtractReport> ExtractImages(const std::filesystem::path& archive,
                                    const std::filesystem::path& out_dir,
                                    const ExtractOptions& options = {}, const Progress& progress = {});

}  // namespace asbuilt::image
