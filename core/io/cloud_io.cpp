#include "core/io/cloud_io.h"
#include "core/common/ascii_text.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>

#include "core/io/las/las_format.h"
#include "core/io/pcd/pcd_format.h"
#include "core/io/ply/ply_format.h"
#include "core/io/text/text_format.h"

namespace asbuilt::io {

namespace {

bool StartsWith(const std::string& data, std::string_view prefix) {
  return data.size() >= prefix.size() && std::memcmp(data.data(), prefix.data(), prefix.size()) == 0;
}

// PCD headers start with an optional comment, then VERSION/FIELDS lines.
bool LooksLikePcd(const std::string& head) {
  size_t pos = 0;
  while (pos < head.size()) {
    const size_t end = std::min(head.find('\n', pos), head.size());
    std::string_view line(head.data() + pos, end - pos);
    if (!line.empty() && line[0] == '#') {
      if (line.find(".PCD") != std::string_view::npos) return true;
      pos = end + 1;
      continue;
    }
    return line.rfind("VERSION", 0) == 0 || line.rfind("FIELDS", 0) == 0;
  }
  return false;
}

Error UnsupportedLaz(const std::string& path) {
  return MakeError(ErrorCode::kUnsupportedFormat,
                   path + ": LAZ (LASzip-compressed LAS) is not supported yet; decompress it to "
                          ".las first (e.g. `laszip -i f.laz -o f.las` or PDAL)");
}

Error UnsupportedE57(const std::string& path) {
  return MakeError(ErrorCode::kUnsupportedFormat,
                   path + ": E57 is not supported yet; export the scan as PLY, LAS, PTS or PCD "
                          "(e.g. with CloudCompare or the scanner's software)");
}

}  // namespace

std::string_view CloudFormatName(CloudFormat format) {
  switch (format) {
    case CloudFormat::kPly: return "ply";
    case CloudFormat::kPcd: return "pcd";
    case CloudFormat::kLas: return "las";
    case CloudFormat::kLaz: return "laz";
    case CloudFormat::kE57: return "e57";
    case CloudFormat::kText: return "text";
    case CloudFormat::kUnknown: break;
  }
  return "unknown";
}

CloudFormat CloudFormatFromExtension(std::string_view path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash)) {
    return CloudFormat::kUnknown;
  }
  const std::string ext = AsciiLower(path.substr(dot + 1));
  if (ext == "ply") return CloudFormat::kPly;
  if (ext == "pcd") return CloudFormat::kPcd;
  if (ext == "las") return CloudFormat::kLas;
  if (ext == "laz") return CloudFormat::kLaz;
  if (ext == "e57") return CloudFormat::kE57;
  if (ext == "xyz" || ext == "txt" || ext == "csv" || ext == "pts" || ext == "asc") {
    return CloudFormat::kText;
  }
  return CloudFormat::kUnknown;
}

Result<CloudFormat> DetectCloudFormat(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return MakeError(ErrorCode::kNotFound, path + ": cannot open: " + std::strerror(errno));
  }
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  if (head.empty()) return MakeError(ErrorCode::kInvalidData, path + ": byte 0: file is empty");

  if (StartsWith(head, "ply\n") || StartsWith(head, "ply\r\n")) return CloudFormat::kPly;
  if (StartsWith(head, "LASF")) {
    return IsLazHeader(reinterpret_cast<const uint8_t*>(head.data()), head.size()) ? CloudFormat::kLaz
                                                                                    : CloudFormat::kLas;
  }
  if (StartsWith(head, "ASTM-E57")) return CloudFormat::kE57;
  if (LooksLikePcd(head)) return CloudFormat::kPcd;
  const CloudFormat by_ext = CloudFormatFromExtension(path);
  if (by_ext == CloudFormat::kLaz || by_ext == CloudFormat::kE57) return by_ext;
  // Text needs the extension, or content that is plainly text.
  const bool printable = std::all_of(head.begin(), head.end(), [](unsigned char c) {
    return c == '\n' || c == '\r' || c == '\t' || (c >= 32 && c < 127);
  });
  if (by_ext == CloudFormat::kText || (by_ext == CloudFormat::kUnknown && printable)) {
    return CloudFormat::kText;
  }
  return CloudFormat::kUnknown;
}

Result<ReadResult> ReadPointCloud(const std::string& path, const ReadOptions& options) {
  auto format = DetectCloudFormat(path);
  if (!format.ok()) return format.error();
  switch (*format) {
    case CloudFormat::kPly: return ReadPly(path, options);
    case CloudFormat::kPcd: return ReadPcd(path, options);
    case CloudFormat::kLas: return ReadLas(path, options);
    case CloudFormat::kText: return ReadText(path, options);
    case CloudFormat::kLaz: return UnsupportedLaz(path);
    case CloudFormat::kE57: return UnsupportedE57(path);
    case CloudFormat::kUnknown: break;
  }
  return MakeError(ErrorCode::kUnsupportedFormat,
                   path + ": byte 0: not a point-cloud format AsBuilt reads (PLY, PCD, LAS 1.0-1.4, "
                          "XYZ/CSV/PTS/ASC text)");
}

Status WritePointCloud(const std::string& path, const PointCloud& cloud, const WriteOptions& options) {
  switch (CloudFormatFromExtension(path)) {
    case CloudFormat::kPly: return WritePly(path, cloud, options);
    case CloudFormat::kPcd: return WritePcd(path, cloud, options);
    case CloudFormat::kLas: return WriteLas(path, cloud, options);
    case CloudFormat::kText: return WriteText(path, cloud, options);
    case CloudFormat::kLaz: return UnsupportedLaz(path);
    case CloudFormat::kE57: return UnsupportedE57(path);
    case CloudFormat::kUnknown: break;
  }
  return MakeError(ErrorCode::kInvalidArgument,
                   path + ": unknown output format; use .ply, .pcd, .las, .xyz, .csv or .pts");
}

}  // namespace asbuilt::io
