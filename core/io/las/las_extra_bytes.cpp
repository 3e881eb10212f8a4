#include "core/io/las/las_extra_bytes.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/io/base/endian.h"

namespace asbuilt::io::las {

namespace {

constexpr uint8_t kScaleBit = 1 << 3;
constexpr uint8_t kOffsetBit = 1 << 4;

std::string FixedString(const uint8_t* p, size_t n) {
  size_t len = 0;
  while (len < n && p[len] != 0) ++len;
  return std::string(reinterpret_cast<const char*>(p), len);
}

// Element type and count of a data type (arrays 11-30 have 2 or 3 elements).
struct Shape {
  std::optional<ScalarType> type;
  int count = 1;
};

Shape ShapeOf(uint8_t data_type) {
  if (data_type >= 1 && data_type <= 10) return {ScalarTypeFromLas(data_type), 1};
  if (data_type >= 11 && data_type <= 30) {
    const auto base = static_cast<uint8_t>((data_type - 11) % 10 + 1);
    return {ScalarTypeFromLas(base), data_type <= 20 ? 2 : 3};
  }
  return {};
}

}  // namespace

std::optional<ScalarType> ScalarTypeFromLas(uint8_t data_type) {
  switch (data_type) {
    case 1: return ScalarType::kUInt8;
    case 2: return ScalarType::kInt8;
    case 3: return ScalarType::kUInt16;
    case 4: return ScalarType::kInt16;
    case 5: return ScalarType::kUInt32;
    case 6: return ScalarType::kInt32;
    case 7: return ScalarType::kUInt64;
    case 8: return ScalarType::kInt64;
    case 9: return ScalarType::kFloat32;
    case 10: return ScalarType::kFloat64;
    default: return std::nullopt;
  }
}

uint8_t LasDataTypeFrom(ScalarType type) {
  switch (type) {
    case ScalarType::kUInt8: return 1;
    case ScalarType::kInt8: return 2;
    case ScalarType::kUInt16: return 3;
    case ScalarType::kInt16: return 4;
    case ScalarType::kUInt32: return 5;
    case ScalarType::kInt32: return 6;
    case ScalarType::kUInt64: return 7;
    case ScalarType::kInt64: return 8;
    case ScalarType::kFloat32: return 9;
    case ScalarType::kFloat64: return 10;
  }
  return 10;
}

std::vector<ExtraBytesDescriptor> ParseExtraBytesVlr(std::span<const uint8_t> payload,
                                                     std::vector<std::string>& warnings) {
  std::vector<ExtraBytesDescriptor> out;
  if (payload.size() % kExtraBytesDescriptorSize != 0) {
    warnings.push_back("extra bytes VLR of " + std::to_string(payload.size()) +
                       " bytes is not a whole number of 192-byte descriptors");
  }
  for (size_t at = 0; at + kExtraBytesDescriptorSize <= payload.size();
       at += kExtraBytesDescriptorSize) {
    const uint8_t* d = payload.data() + at;
    ExtraBytesDescriptor e;
    e.data_type = d[2];
    e.options = d[3];
    e.name = FixedString(d + 4, 32);
    for (int i = 0; i < 3; ++i) {
      e.scale[i] = LoadLE<double>(d + 112 + 8 * i);
      e.offset[i] = LoadLE<double>(d + 136 + 8 * i);
    }
    e.description = FixedString(d + 160, 32);
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<uint8_t> SerializeExtraBytesVlr(std::span<const ExtraBytesDescriptor> descriptors) {
  std::vector<uint8_t> out(descriptors.size() * kExtraBytesDescriptorSize, 0);
  for (size_t k = 0; k < descriptors.size(); ++k) {
    const auto& e = descriptors[k];
    uint8_t* d = out.data() + k * kExtraBytesDescriptorSize;
    d[2] = e.data_type;
    d[3] = e.options;
    std::memcpy(d + 4, e.name.data(), std::min<size_t>(32, e.name.size()));
    for (int i = 0; i < 3; ++i) {
      StoreLE<double>(d + 112 + 8 * i, e.scale[i]);
      StoreLE<double>(d + 136 + 8 * i, e.offset[i]);
    }
    std::memcpy(d + 160, e.description.data(), std::min<size_t>(32, e.description.size()));
  }
  return out;
}

std::vector<ExtraBytesColumn> LayoutExtraBytes(std::span<const ExtraBytesDescriptor> descriptors,
                                               uint16_t standard_length, uint16_t record_length,
                                               std::vector<std::string>& warnings) {
  std::vector<ExtraBytesColumn> columns;
  size_t at = standard_length;
  for (const auto& e : descriptors) {
    if (e.data_type > 30) {
      warnings.push_back("extra bytes \"" + e.name + "\" have unknown data type " +
                         std::to_string(e.data_type) + "; they and later ones are skipped");
      at = record_length;
      break;
    }
    const Shape shape = ShapeOf(e.data_type);
    const size_t element = shape.type ? ScalarTypeSize(*shape.type) : 0;
    const size_t bytes = shape.type ? element * shape.count : e.options;
    if (!shape.type) {
      if (at + bytes <= record_length) {
        warnings.push_back("extra bytes \"" + e.name + "\" have undocumented type " +
                           std::to_string(e.data_type) + "; skipped");
      }
    } else if (at + bytes <= record_length) {
      for (int k = 0; k < shape.count; ++k) {
        ExtraBytesColumn c;
        c.name = shape.count == 1 ? e.name : e.name + "_" + std::to_string(k);
        c.stored_type = *shape.type;
        c.record_offset = static_cast<uint16_t>(at + k * element);
        const bool has_scale = (e.options & kScaleBit) && std::isfinite(e.scale[k]);
        const bool has_offset = (e.options & kOffsetBit) && std::isfinite(e.offset[k]);
        c.scaled = has_scale || has_offset;
        c.scale = has_scale ? e.scale[k] : 1.0;
        c.offset = has_offset ? e.offset[k] : 0.0;
        columns.push_back(std::move(c));
      }
    }
    if (at + bytes > record_length) {
      warnings.push_back("extra bytes \"" + e.name + "\" lie beyond the " +
                         std::to_string(record_length) + "-byte record; ignored");
      at = record_length;
      break;
    }
    at += bytes;
  }
  if (at < record_length) {
    warnings.push_back(std::to_string(record_length - at) +
                       " bytes per record are not described by an extra bytes VLR; skipped");
  }
  return columns;
}

}  // namespace asbuilt::io::las
