#include "core/io/las/las_laz.h"

#include <cstring>

#include "core/io/base/endian.h"
#include "core/io/las/las_format.h"
#include "core/io/las/las_header.h"

namespace asbuilt::io {
namespace las {

bool IsLazPointFormatByte(uint8_t point_format_byte) { return (point_format_byte & 0xC0) != 0; }

bool IsLaszipVlr(std::string_view user_id, uint16_t record_id) {
  return record_id == kLaszipRecordId && user_id == kLaszipUserId;
}

Error LazError(const std::string& path) {
  return MakeError(ErrorCode::kUnsupportedFormat,
                   path +
                       ": LAZ (LASzip-compressed LAS) is not supported yet; decompress it to .las "
                       "first (e.g. `laszip -i f.laz -o f.las` or PDAL)");
}

}  // namespace las

bool IsLazHeader(const uint8_t* header, size_t size) {
  if (header == nullptr || size <= las::kOffsetPointFormat || std::memcmp(header, "LASF", 4) != 0) {
    return false;
  }
  if (las::IsLazPointFormatByte(header[las::kOffsetPointFormat])) return true;
  // Look for the laszip VLR among the VLRs the caller handed us.
  if (size < las::kHeaderSize12) return false;
  const uint16_t header_size = LoadLE<uint16_t>(header + las::kOffsetHeaderSize);
  const uint32_t vlr_count = LoadLE<uint32_t>(header + 100);
  constexpr size_t kVlrHeader = 54;
  size_t at = header_size;
  for (uint32_t i = 0; i < vlr_count && at + kVlrHeader <= size; ++i) {
    const uint8_t* v = header + at;
    size_t user_len = 0;
    while (user_len < 16 && v[2 + user_len] != 0) ++user_len;
    const std::string_view user(reinterpret_cast<const char*>(v + 2), user_len);
    if (las::IsLaszipVlr(user, LoadLE<uint16_t>(v + 18))) return true;
    at += kVlrHeader + LoadLE<uint16_t>(v + 20);
  }
  return false;
}

}  // namespace asbuilt::io
