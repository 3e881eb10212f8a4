#include "core/io/las/las_header.h"

#include <cmath>
#include <cstring>

#include "core/io/base/endian.h"
#include "core/io/las/las_laz.h"
#include "core/io/las/las_point_layout.h"

namespace asbuilt::io::las {

uint64_t LasHeader::point_count() const {
  if (version_minor >= 4 && (point_count_64 != 0 || legacy_point_count == 0)) {
    return point_count_64;
  }
  return legacy_point_count;
}

size_t StandardHeaderSize(int minor) {
  if (minor >= 4) return kHeaderSize14;
  if (minor == 3) return kHeaderSize13;
  return kHeaderSize12;
}

Error LasError(const std::string& path, uint64_t at, std::string_view reason, ErrorCode code) {
  return MakeError(code, path + ": byte " + std::to_string(at) + ": " + std::string(reason));
}

namespace {

std::string FixedString(const uint8_t* p, size_t n) {
  size_t len = 0;
  while (len < n && p[len] != 0) ++len;
  return std::string(reinterpret_cast<const char*>(p), len);
}

void PutFixedString(uint8_t* p, size_t n, const std::string& s) {
  std::memcpy(p, s.data(), std::min(n, s.size()));
}

void ParseFields(const uint8_t* b, LasHeader& h) {
  h.file_source_id = LoadLE<uint16_t>(b + 4);
  h.global_encoding = LoadLE<uint16_t>(b + 6);
  std::memcpy(h.project_guid.data(), b + 8, 16);
  h.version_major = b[24];
  h.version_minor = b[25];
  h.system_identifier = FixedString(b + 26, 32);
  h.generating_software = FixedString(b + 58, 32);
  h.creation_day = LoadLE<uint16_t>(b + 90);
  h.creation_year = LoadLE<uint16_t>(b + 92);
  h.header_size = LoadLE<uint16_t>(b + kOffsetHeaderSize);
  h.offset_to_point_data = LoadLE<uint32_t>(b + kOffsetPointDataOffset);
  h.number_of_vlrs = LoadLE<uint32_t>(b + 100);
  h.point_format_byte = b[kOffsetPointFormat];
  h.record_length = LoadLE<uint16_t>(b + kOffsetRecordLength);
  h.legacy_point_count = LoadLE<uint32_t>(b + kOffsetLegacyCount);
  for (int i = 0; i < 5; ++i) h.legacy_points_by_return[i] = LoadLE<uint32_t>(b + 111 + 4 * i);
  for (int i = 0; i < 3; ++i) {
    h.scale[i] = LoadLE<double>(b + kOffsetScale + 8 * i);
    h.offset[i] = LoadLE<double>(b + kOffsetOffset + 8 * i);
    // Bounds are stored max X, min X, max Y, min Y, max Z, min Z.
    h.max[i] = LoadLE<double>(b + kOffsetBounds + 16 * i);
    h.min[i] = LoadLE<double>(b + kOffsetBounds + 16 * i + 8);
  }
}

void ParseExtendedFields(const uint8_t* b, LasHeader& h) {
  if (h.version_minor >= 3) h.waveform_data_start = LoadLE<uint64_t>(b + 227);
  if (h.version_minor >= 4) {
    h.evlr_start = LoadLE<uint64_t>(b + 235);
    h.evlr_count = LoadLE<uint32_t>(b + 243);
    h.point_count_64 = LoadLE<uint64_t>(b + kOffsetPointCount14);
    for (int i = 0; i < 15; ++i) h.points_by_return_64[i] = LoadLE<uint64_t>(b + 255 + 8 * i);
  }
}

std::string Version(const LasHeader& h) {
  return std::to_string(h.version_major) + "." + std::to_string(h.version_minor);
}

Status CheckLayoutFields(const LasHeader& h, uint64_t file_size, const std::string& path) {
  const size_t standard = StandardHeaderSize(h.version_minor);
  if (h.header_size < standard) {
    return LasError(path, kOffsetHeaderSize,
                    "header size " + std::to_string(h.header_size) + " is smaller than the " +
                        std::to_string(standard) + " bytes of a LAS " + Version(h) + " header");
  }
  if (h.header_size > file_size) {
    return LasError(path, file_size,
                    "truncated header: it declares " + std::to_string(h.header_size) +
                        " bytes but the file has " + std::to_string(file_size));
  }
  if (h.offset_to_point_data < h.header_size) {
    return LasError(path, kOffsetPointDataOffset,
                    "offset to point data " + std::to_string(h.offset_to_point_data) +
                        " lies inside the " + std::to_string(h.header_size) + "-byte header");
  }
  if (h.offset_to_point_data > file_size) {
    return LasError(path, kOffsetPointDataOffset,
                    "offset to point data " + std::to_string(h.offset_to_point_data) +
                        " lies beyond the end of the file (" + std::to_string(file_size) +
                        " bytes)");
  }
  if (h.point_format() > kMaxPointFormat) {
    return LasError(path, kOffsetPointFormat,
                    "point data record format " + std::to_string(h.point_format()) +
                        " is not supported (LAS defines 0-10)",
                    ErrorCode::kUnsupportedFormat);
  }
  const uint16_t needed = StandardRecordLength(h.point_format());
  if (h.record_length < needed) {
    return LasError(path, kOffsetRecordLength,
                    "point record length " + std::to_string(h.record_length) +
                        " is shorter than the " + std::to_string(needed) +
                        " bytes of point format " + std::to_string(h.point_format()));
  }
  return Status::Ok();
}

Status CheckScaleOffset(const LasHeader& h, const std::string& path) {
  static constexpr char kAxis[] = {'X', 'Y', 'Z'};
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(h.scale[i]) || h.scale[i] == 0.0) {
      return LasError(path, kOffsetScale + 8 * i,
                      std::string(1, kAxis[i]) + " scale factor " + std::to_string(h.scale[i]) +
                          " is zero or not finite");
    }
    if (!std::isfinite(h.offset[i])) {
      return LasError(path, kOffsetOffset + 8 * i,
                      std::string(1, kAxis[i]) + " offset is not finite");
    }
  }
  return Status::Ok();
}

// The declared points must fit in the file before anyone allocates them.
Status CheckPointCount(const LasHeader& h, uint64_t file_size, const std::string& path,
                       std::vector<std::string>& warnings) {
  const uint64_t count_at = h.version_minor >= 4 && h.point_count_64 != 0 ? kOffsetPointCount14
                                                                          : kOffsetLegacyCount;
  if (h.version_minor >= 4 && h.point_count_64 != 0 && h.legacy_point_count != 0 &&
      h.point_count_64 != h.legacy_point_count) {
    warnings.push_back("legacy point count " + std::to_string(h.legacy_point_count) +
                       " disagrees with the 64-bit count " + std::to_string(h.point_count_64) +
                       "; using the 64-bit count");
  }
  const uint64_t count = h.point_count();
  if (count == 0) return LasError(path, count_at, "the header declares no points");
  const uint64_t available = file_size - h.offset_to_point_data;
  if (count > available / h.record_length) {
    return LasError(path, count_at,
                    "the header declares " + std::to_string(count) + " points of " +
                        std::to_string(h.record_length) + " bytes from byte " +
                        std::to_string(h.offset_to_point_data) + ", but only " +
                        std::to_string(available) +
                        " bytes follow (truncated file or a count that lies)");
  }
  return Status::Ok();
}

}  // namespace

Result<LasHeader> ParseLasHeader(std::span<const uint8_t> bytes, uint64_t file_size,
                                 const std::string& path, std::vector<std::string>& warnings) {
  if (bytes.size() < 4 || std::memcmp(bytes.data(), "LASF", 4) != 0) {
    return LasError(path, 0, "not a LAS file: it does not start with \"LASF\"");
  }
  if (bytes.size() < kHeaderSize12) {
    return LasError(path, bytes.size(),
                    "truncated header: the file has " + std::to_string(file_size) +
                        " bytes, a LAS header needs at least " + std::to_string(kHeaderSize12));
  }
  LasHeader h;
  ParseFields(bytes.data(), h);
  if (h.version_major != 1 || h.version_minor > 4) {
    return LasError(path, 24, "LAS version " + Version(h) + " is not supported (1.0-1.4 are)",
                    ErrorCode::kUnsupportedFormat);
  }
  if (IsLazPointFormatByte(h.point_format_byte)) return LazError(path);
  const size_t standard = StandardHeaderSize(h.version_minor);
  if (bytes.size() < standard) {
    return LasError(path, bytes.size(),
                    "truncated header: a LAS " + Version(h) + " header needs " +
                        std::to_string(standard) + " bytes, the file has " +
                        std::to_string(file_size));
  }
  ParseExtendedFields(bytes.data(), h);
  if (auto s = CheckLayoutFields(h, file_size, path); !s) return s.error();
  if (auto s = CheckScaleOffset(h, path); !s) return s.error();
  if (auto s = CheckPointCount(h, file_size, path, warnings); !s) return s.error();
  if (MinimumMinorVersion(h.point_format()) > h.version_minor) {
    warnings.push_back("point format " + std::to_string(h.point_format()) +
                       " is not defined in LAS " + Version(h) + "; read by its LAS 1.4 layout");
  }
  return h;
}

std::vector<uint8_t> SerializeLasHeader(const LasHeader& h) {
  std::vector<uint8_t> out(StandardHeaderSize(h.version_minor), 0);
  uint8_t* b = out.data();
  std::memcpy(b, "LASF", 4);
  StoreLE<uint16_t>(b + 4, h.file_source_id);
  StoreLE<uint16_t>(b + 6, h.global_encoding);
  std::memcpy(b + 8, h.project_guid.data(), 16);
  b[24] = h.version_major;
  b[25] = h.version_minor;
  PutFixedString(b + 26, 32, h.system_identifier);
  PutFixedString(b + 58, 32, h.generating_software);
  StoreLE<uint16_t>(b + 90, h.creation_day);
  StoreLE<uint16_t>(b + 92, h.creation_year);
  StoreLE<uint16_t>(b + kOffsetHeaderSize, h.header_size);
  StoreLE<uint32_t>(b + kOffsetPointDataOffset, h.offset_to_point_data);
  StoreLE<uint32_t>(b + 100, h.number_of_vlrs);
  b[kOffsetPointFormat] = h.point_format_byte;
  StoreLE<uint16_t>(b + kOffsetRecordLength, h.record_length);
  StoreLE<uint32_t>(b + kOffsetLegacyCount, h.legacy_point_count);
  for (int i = 0; i < 5; ++i) StoreLE<uint32_t>(b + 111 + 4 * i, h.legacy_points_by_return[i]);
  for (int i = 0; i < 3; ++i) {
    StoreLE<double>(b + kOffsetScale + 8 * i, h.scale[i]);
    StoreLE<double>(b + kOffsetOffset + 8 * i, h.offset[i]);
    StoreLE<double>(b + kOffsetBounds + 16 * i, h.max[i]);
    StoreLE<double>(b + kOffsetBounds + 16 * i + 8, h.min[i]);
  }
  if (h.version_minor >= 3) StoreLE<uint64_t>(b + 227, h.waveform_data_start);
  if (h.version_minor >= 4) {
    StoreLE<uint64_t>(b + 235, h.evlr_start);
    StoreLE<uint32_t>(b + 243, h.evlr_count);
    StoreLE<uint64_t>(b + kOffsetPointCount14, h.point_count_64);
    for (int i = 0; i < 15; ++i) StoreLE<uint64_t>(b + 255 + 8 * i, h.points_by_return_64[i]);
  }
  return out;
}

}  // namespace asbuilt::io::las
