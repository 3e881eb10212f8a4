#include "server/inspect/content_sniffer.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include "core/common/ascii_text.h"

namespace asbuilt::inspect {

namespace {

constexpr size_t kSniffBytes = 4096;

bool StartsWith(std::string_view data, std::string_view prefix) {
  return data.substr(0, prefix.size()) == prefix;
}

// POSIX and GNU tar put "ustar" at byte 257; a pre-POSIX (v7) header has no
// magic, so its checksum (bytes 148..155, octal, computed with those bytes
// as spaces) is what identifies it.
bool LooksLikeTar(std::string_view head) {
  if (head.size() < 512) return false;
  if (head.substr(257, 5) == "ustar") return true;
  unsigned long stored = 0;
  bool digits = false;
  for (size_t i = 148; i < 156; ++i) {
    const char c = head[i];
    if (c >= '0' && c <= '7') {
      stored = stored * 8 + static_cast<unsigned long>(c - '0');
      digits = true;
    } else if (c != ' ' && c != '\0') {
      return false;
    }
  }
  if (!digits || head[0] == '\0') return false;
  unsigned long sum = 0;
  for (size_t i = 0; i < 512; ++i) {
    sum += (i >= 148 && i < 156) ? 32u : static_cast<unsigned char>(head[i]);
  }
  return sum == stored;
}

// Same rule as core/io's detector: an optional "# .PCD" comment, then
// VERSION or FIELDS.
bool LooksLikePcd(std::string_view head) {
  size_t pos = 0;
  while (pos < head.size()) {
    const size_t end = std::min(head.find('\n', pos), head.size());
    const std::string_view line = head.substr(pos, end - pos);
    if (!line.empty() && line[0] == '#') {
      if (line.find(".PCD") != std::string_view::npos) return true;
      pos = end + 1;
      continue;
    }
    return StartsWith(line, "VERSION") || StartsWith(line, "FIELDS");
  }
  return false;
}

std::string_view SkipBomAndSpace(std::string_view head) {
  if (StartsWith(head, "\xEF\xBB\xBF")) head.remove_prefix(3);
  while (!head.empty() && IsAsciiSpace(head.front())) head.remove_prefix(1);
  return head;
}

// Text as the readers accept it: printable ASCII or UTF-8 (bytes >= 0x80),
// tabs and line breaks; no NUL or other control bytes.
bool LooksLikeText(std::string_view head) {
  return std::all_of(head.begin(), head.end(), [](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    return c == '\n' || c == '\r' || c == '\t' || c >= 32;
  }) && std::none_of(head.begin(), head.end(), [](char ch) { return ch == 127; });
}

}  // namespace

ContentKind SniffBytes(std::string_view head) {
  if (head.empty()) return ContentKind::kEmpty;
  if (StartsWith(head, "ply\n") || StartsWith(head, "ply\r\n")) return ContentKind::kPly;
  if (StartsWith(head, "LASF")) {
    // Bits 6/7 of the point format byte (offset 104) mark LASzip data.
    const bool laz = head.size() > 104 && (static_cast<unsigned char>(head[104]) & 0xC0) != 0;
    return laz ? ContentKind::kLaz : ContentKind::kLas;
  }
  if (StartsWith(head, "ASTM-E57")) return ContentKind::kE57;
  if (StartsWith(head, "PK\x03\x04") || StartsWith(head, "PK\x05\x06") ||
      StartsWith(head, "PK\x07\x08")) {
    return ContentKind::kZip;
  }
  if (StartsWith(head, "\x1F\x8B")) return ContentKind::kGzip;
  if (StartsWith(head, "BZh")) return ContentKind::kBzip2;
  if (StartsWith(head, std::string_view("\xFD" "7zXZ\0", 6))) return ContentKind::kXz;
  if (StartsWith(head, "7z\xBC\xAF\x27\x1C")) return ContentKind::kSevenZip;
  if (StartsWith(head, "\xFF\xD8\xFF")) return ContentKind::kJpeg;
  if (StartsWith(head, "\x89PNG\r\n\x1A\n")) return ContentKind::kPng;
  if (StartsWith(head, std::string_view("II*\0", 4)) || StartsWith(head, std::string_view("MM\0*", 4))) {
    return ContentKind::kTiff;
  }
  if (LooksLikeTar(head)) return ContentKind::kTar;
  const std::string_view text = SkipBomAndSpace(head);
  if (StartsWith(text, "ISO-10303-21")) return ContentKind::kStep;
  if (LooksLikePcd(head)) return ContentKind::kPcd;
  if (!LooksLikeText(head)) return ContentKind::kBinary;
  if (!text.empty() && (text.front() == '{' || text.front() == '[')) return ContentKind::kJson;
  return ContentKind::kText;
}

Result<ContentKind> SniffContent(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    const ErrorCode code = errno == ENOENT ? ErrorCode::kNotFound : ErrorCode::kIoError;
    return MakeError(code, file.string() + ": cannot open: " + std::strerror(errno));
  }
  std::string head(kSniffBytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  if (in.bad()) return MakeError(ErrorCode::kIoError, file.string() + ": read failed");
  head.resize(static_cast<size_t>(in.gcount()));
  return SniffBytes(head);
}

std::string_view DescribeContent(ContentKind kind) {
  switch (kind) {
    case ContentKind::kEmpty: return "an empty file";
    case ContentKind::kPly: return "a PLY point cloud";
    case ContentKind::kLas: return "a LAS point cloud";
    case ContentKind::kLaz: return "a LAZ (compressed LAS) point cloud";
    case ContentKind::kPcd: return "a PCD point cloud";
    case ContentKind::kE57: return "an E57 scan";
    case ContentKind::kTar: return "a tar archive";
    case ContentKind::kGzip: return "a gzip-compressed file";
    case ContentKind::kZip: return "a zip archive";
    case ContentKind::kBzip2: return "a bzip2-compressed file";
    case ContentKind::kXz: return "an xz-compressed file";
    case ContentKind::kSevenZip: return "a 7-Zip archive";
    case ContentKind::kJpeg: return "a single JPEG image";
    case ContentKind::kPng: return "a single PNG image";
    case ContentKind::kTiff: return "a single TIFF image";
    case ContentKind::kStep: return "an IFC/STEP-21 model";
    case ContentKind::kJson: return "a JSON document";
    case ContentKind::kText: return "a text file";
    case ContentKind::kBinary: break;
  }
  return "binary data of no known format";
}

Error WrongKindError(const std::filesystem::path& file, ContentKind found,
                     std::string_view expected) {
  std::string message = file.string() + ": looks like ";
  message += DescribeContent(found);
  message += ", not ";
  message += expected;
  return MakeError(ErrorCode::kInvalidData, std::move(message));
}

}  // namespace asbuilt::inspect
