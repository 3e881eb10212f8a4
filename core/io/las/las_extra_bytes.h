// The Extra Bytes VLR (user "LASF_Spec", record 4): descriptors of the bytes
// a record holds beyond its format's standard length.
//
// Each described scalar becomes a ScalarField of its stored type (bit for bit
// on a round trip); a descriptor with a scale or offset gives a float64 field
// of the scaled value instead, since that is the value the producer meant.
// The deprecated array types (11-30) become "<name>_0", "<name>_1"[, "_2"].
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/cloud/scalar_field.h"

namespace asbuilt::io::las {

inline constexpr size_t kExtraBytesDescriptorSize = 192;

struct ExtraBytesDescriptor {
  uint8_t data_type = 0;  // 0 = undocumented (options = byte count), 1-10 scalars, 11-30 arrays
  uint8_t options = 0;    // bit 3: scale valid, bit 4: offset valid
  std::string name;       // at most 32 bytes
  std::string description;
  std::array<double, 3> scale{1, 1, 1};
  std::array<double, 3> offset{0, 0, 0};
};

// One scalar in the record's extra bytes.
struct ExtraBytesColumn {
  std::string name;
  ScalarType stored_type = ScalarType::kUInt8;
  uint16_t record_offset = 0;  // from the start of the record
  bool scaled = false;
  double scale = 1.0;
  double offset = 0.0;
  ScalarType field_type() const { return scaled ? ScalarType::kFloat64 : stored_type; }
};

// LAS extra-bytes data type (1-10) <-> ScalarType.
std::optional<ScalarType> ScalarTypeFromLas(uint8_t data_type);
uint8_t LasDataTypeFrom(ScalarType type);

std::vector<ExtraBytesDescriptor> ParseExtraBytesVlr(std::span<const uint8_t> payload,
                                                     std::vector<std::string>& warnings);
std::vector<uint8_t> SerializeExtraBytesVlr(std::span<const ExtraBytesDescriptor> descriptors);

// Places the descriptors, in order, on the bytes after `standard_length`.
// Undocumented descriptors and bytes no descriptor covers are skipped with a
// warning; descriptors past the record's end are dropped with a warning.
std::vector<ExtraBytesColumn> LayoutExtraBytes(std::span<const ExtraBytesDescriptor> descriptors,
                                               uint16_t standard_length, uint16_t record_length,
                                               std::vector<std::string>& warnings);

}  // namespace asbuilt::io::las
