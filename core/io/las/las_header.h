// The LAS public header block (LAS 1.0-1.4): parsing with validation of
// everything a reader relies on, and serialization for the writer.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"

namespace asbuilt::io::las {

// Public header block sizes by version: 1.0-1.2, 1.3 (+ waveform start),
// 1.4 (+ EVLRs and 64-bit counts).
inline constexpr size_t kHeaderSize12 = 227;
inline constexpr size_t kHeaderSize13 = 235;
inline constexpr size_t kHeaderSize14 = 375;

// Global encoding bits.
inline constexpr uint16_t kGpsStandardTimeBit = 1 << 0;
inline constexpr uint16_t kWaveformInternalBit = 1 << 1;
inline constexpr uint16_t kWaveformExternalBit = 1 << 2;
inline constexpr uint16_t kSyntheticReturnsBit = 1 << 3;
inline constexpr uint16_t kWktBit = 1 << 4;

// Byte offsets of fields that error messages point at.
inline constexpr uint64_t kOffsetHeaderSize = 94;
inline constexpr uint64_t kOffsetPointDataOffset = 96;
inline constexpr uint64_t kOffsetPointFormat = 104;
inline constexpr uint64_t kOffsetRecordLength = 105;
inline constexpr uint64_t kOffsetLegacyCount = 107;
inline constexpr uint64_t kOffsetScale = 131;
inline constexpr uint64_t kOffsetOffset = 155;
inline constexpr uint64_t kOffsetBounds = 179;
inline constexpr uint64_t kOffsetPointCount14 = 247;

struct LasHeader {
  uint16_t file_source_id = 0;
  uint16_t global_encoding = 0;
  std::array<uint8_t, 16> project_guid{};
  uint8_t version_major = 1;
  uint8_t version_minor = 2;
  std::string system_identifier;    // at most 32 bytes
  std::string generating_software;  // at most 32 bytes
  uint16_t creation_day = 0;
  uint16_t creation_year = 0;
  uint16_t header_size = 0;
  uint32_t offset_to_point_data = 0;
  uint32_t number_of_vlrs = 0;
  uint8_t point_format_byte = 0;  // as stored: bits 6/7 mark LAZ
  uint16_t record_length = 0;
  uint32_t legacy_point_count = 0;
  std::array<uint32_t, 5> legacy_points_by_return{};
  std::array<double, 3> scale{0.001, 0.001, 0.001};
  std::array<double, 3> offset{0, 0, 0};
  std::array<double, 3> min{0, 0, 0};
  std::array<double, 3> max{0, 0, 0};
  uint64_t waveform_data_start = 0;  // 1.3+
  uint64_t evlr_start = 0;           // 1.4
  uint32_t evlr_count = 0;           // 1.4
  uint64_t point_count_64 = 0;       // 1.4
  std::array<uint64_t, 15> points_by_return_64{};  // 1.4

  int point_format() const { return point_format_byte & 0x3F; }
  // The count a reader uses: the 64-bit field in 1.4 (the legacy one when a
  // 1.4 writer left the 64-bit one zero), else the legacy field.
  uint64_t point_count() const;
};

// The standard header size of LAS 1.<minor>.
size_t StandardHeaderSize(int minor);

// "<path>: byte <at>: <reason>" as an Error.
Error LasError(const std::string& path, uint64_t at, std::string_view reason,
               ErrorCode code = ErrorCode::kInvalidData);

// Parses and validates the header from the file's first bytes (at least the
// standard header size of its version, when the file has that many).
// Checks the signature, version, header size, scale/offset (finite, scale
// non-zero), point format and record length, and that the declared points
// fit between offset_to_point_data and the end of the file, so a reader may
// allocate the declared count. LAZ files give the kUnsupportedFormat error of
// LazError(). Non-fatal oddities are appended to `warnings`.
Result<LasHeader> ParseLasHeader(std::span<const uint8_t> bytes, uint64_t file_size,
                                 const std::string& path, std::vector<std::string>& warnings);

// The standard header of version 1.<h.version_minor> (227, 235 or 375 bytes).
std::vector<uint8_t> SerializeLasHeader(const LasHeader& h);

}  // namespace asbuilt::io::las
