// The PCD header (PCL's Point Cloud Data format, VERSION 0.7; 0.6 and 0.5
// headers are accepted leniently): fields with SIZE/TYPE/COUNT, WIDTH/HEIGHT,
// VIEWPOINT, POINTS, DATA. One model for reading and writing.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/io/base/file_reader.h"

namespace asbuilt::io {

enum class PcdData { kAscii, kBinary, kBinaryCompressed };
std::string_view PcdDataName(PcdData data);  // "ascii", "binary", "binary_compressed"

struct PcdField {
  std::string name;
  char type = 'F';  // F, I or U
  size_t size = 4;  // bytes per element
  size_t count = 1; // elements per point
  size_t offset = 0;  // bytes from the start of an interleaved record
  ScalarType scalar_type = ScalarType::kFloat32;
};

struct PcdHeader {
  std::string version = "0.7";
  std::vector<PcdField> fields;
  uint64_t width = 0;
  uint64_t height = 1;
  uint64_t points = 0;
  std::array<double, 7> viewpoint = {0, 0, 0, 1, 0, 0, 0};  // tx ty tz qw qx qy qz
  PcdData data = PcdData::kBinary;
  size_t point_size = 0;     // bytes of an interleaved record
  uint64_t data_offset = 0;  // first byte after the DATA line
  uint64_t data_line_offset = 0;
  std::vector<std::string> comments;  // '#' lines other than crs/units
  CoordinateSystem coordinate_system;

  bool organized() const { return height > 1; }
  bool viewpoint_is_identity() const;
  size_t value_count() const;  // values per point (sum of COUNT)
};

// Largest header and record accepted (real ones are a few hundred bytes).
inline constexpr size_t kMaxPcdHeaderBytes = size_t{1} << 20;
inline constexpr size_t kMaxPcdPointSize = size_t{1} << 16;

// Reads and checks the header; leaves `reader` at data_offset.
Result<PcdHeader> ReadPcdHeader(FileReader& reader);

// The header as text (first line "# .PCD v0.7 ..."), ending with the DATA line.
// Offsets and point_size are recomputed from the fields.
std::string FormatPcdHeader(const PcdHeader& header);

std::optional<ScalarType> PcdScalarType(char type, size_t size);
void PcdTypeOf(ScalarType scalar, char& type, size_t& size);

}  // namespace asbuilt::io
