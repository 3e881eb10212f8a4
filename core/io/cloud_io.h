// The format-independent entry point for point-cloud files: detects the
// format from the file's first bytes (the extension only decides for text
// files, and for writing), refuses recognised but unsupported formats (LAZ,
// E57) with a message saying what to do, and dispatches to the readers and
// writers in io/ply, io/pcd, io/las and io/text.
#pragma once

#include <string>
#include <string_view>

#include "core/common/error.h"
#include "core/io/base/read_options.h"

namespace asbuilt::io {

enum class CloudFormat { kUnknown, kPly, kPcd, kLas, kLaz, kE57, kText };

std::string_view CloudFormatName(CloudFormat format);

// From the file's first bytes, falling back to the extension for text files.
// kNotFound/kIoError when the file cannot be opened.
Result<CloudFormat> DetectCloudFormat(const std::string& path);
// From the extension alone (.ply .pcd .las .laz .e57 .xyz .txt .csv .pts .asc).
CloudFormat CloudFormatFromExtension(std::string_view path);

Result<ReadResult> ReadPointCloud(const std::string& path, const ReadOptions& options = {});
// The format follows the extension of `path`.
Status WritePointCloud(const std::string& path, const PointCloud& cloud,
                       const WriteOptions& options = {});

}  // namespace asbuilt::io
