// The PLY header: format line, elements with their properties, comments.
// Reading checks every line and names its byte offset on error; writing
// produces the same structure as text, so reader and writer share one model.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/io/base/file_reader.h"

namespace asbuilt::io {

enum class PlyEncoding { kAscii, kBinaryLittleEndian, kBinaryBigEndian };
std::string_view PlyEncodingName(PlyEncoding encoding);  // "binary_little_endian", ...

struct PlyProperty {
  std::string name;
  ScalarType type = ScalarType::kFloat32;  // for lists: the item type
  bool is_list = false;
  ScalarType count_type = ScalarType::kUInt8;  // lists only: type of the length prefix
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
  uint64_t header_offset = 0;  // byte offset of its "element" line

  bool has_lists() const;
  // Bytes of a binary record with every list empty (the exact size without lists).
  size_t MinBinaryRecordSize() const;
  // Values of an ascii record with every list empty.
  size_t MinAsciiTokens() const;
};

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::kBinaryLittleEndian;
  std::vector<PlyElement> elements;
  std::vector<std::string> comments;  // other than crs/units
  std::vector<std::string> obj_info;
  CoordinateSystem coordinate_system;
  uint64_t data_offset = 0;  // first byte after "end_header\n"

  const PlyElement* Find(std::string_view element_name) const;
};

// Largest header accepted; a real one is a few hundred bytes.
inline constexpr size_t kMaxPlyHeaderBytes = size_t{1} << 20;

// Reads the header from the start of the file; leaves `reader` at data_offset.
Result<PlyHeader> ReadPlyHeader(FileReader& reader);

// The header as text, ending with "end_header\n". Comments crs/units come
// from coordinate_system.
std::string FormatPlyHeader(const PlyHeader& header);

// "float", "uchar", "int32", ...; nullopt for an unknown name.
std::optional<ScalarType> ParsePlyType(std::string_view name);
// The classic PLY name ("char", "uchar", ..., "double"). PLY has no 64-bit
// integers: callers must not pass kInt64/kUInt64 (they get "double").
std::string_view PlyTypeName(ScalarType type);


}  // namespace asbuilt::io
