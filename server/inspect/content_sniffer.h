// What a file looks like from its first bytes, independent of the kind the
// client declared, so a file uploaded as the wrong kind is refused with a
// message saying what it is ("looks like a PLY point cloud, not an image
// archive"). Uploaded blobs carry no extension: only content decides.
#pragma once

#include <filesystem>
#include <string_view>

#include "core/common/error.h"

namespace asbuilt::inspect {

enum class ContentKind {
  kEmpty,
  kPly, kLas, kLaz, kPcd, kE57,  // point clouds (binary or with a magic line)
  kTar, kGzip, kZip, kBzip2, kXz, kSevenZip,  // archives / compressed streams
  kJpeg, kPng, kTiff,           // a single image, not an archive of them
  kStep,                        // ISO-10303-21 (IFC or another STEP schema)
  kJson,                        // first non-blank byte '{' or '['
  kText,                        // printable text otherwise (XYZ/CSV clouds, catalogs)
  kBinary,                      // none of the above
};

// kNotFound / kIoError when the file cannot be read.
Result<ContentKind> SniffContent(const std::filesystem::path& file);
// The same on bytes already read (the first few KiB are enough).
ContentKind SniffBytes(std::string_view head);

// "a PLY point cloud", "a zip archive", "an IFC/STEP-21 model", ...
std::string_view DescribeContent(ContentKind kind);

// "<file>: looks like <what>, not <expected>": the kInvalidData error for a
// file of the wrong kind.
Error WrongKindError(const std::filesystem::path& file, ContentKind found,
                     std::string_view expected);

}  // namespace asbuilt::inspect
