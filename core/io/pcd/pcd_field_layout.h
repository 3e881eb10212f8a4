// How PCD fields map onto PointCloud channels: x y z, normal_x/y/z,
// curvature, rgb/rgba (PCL's packed 0x00RRGGBB), intensity, label,
// object_id; '_' padding is skipped; a field with COUNT n (2..16) becomes
// extra fields name_0 .. name_{n-1}; wider ones (feature histograms such as
// FPFH's 33 bins) are skipped with a warning, as they are descriptors, not
// point attributes. Every other field is kept as an extra field.
#pragma once

#include <string>
#include <vector>

#include "core/io/pcd/pcd_header.h"
#include "core/io/base/point_record_decoder.h"

namespace asbuilt::io {

inline constexpr size_t kMaxPcdCountAsExtras = 16;

struct PcdSlot {
  DecodedField field;
  size_t field_index = 0;    // into header.fields
  size_t element = 0;        // 0 .. count-1
  size_t record_offset = 0;  // bytes into an interleaved record
  size_t value_index = 0;    // position among an ascii line's values
};

struct PcdLayout {
  std::vector<PcdSlot> slots;
  std::vector<std::string> warnings;
};

// Fails (kInvalidData at the DATA line) when x, y or z is missing or has COUNT > 1.
Result<PcdLayout> MakePcdLayout(const PcdHeader& header, const FileReader& reader);

}  // namespace asbuilt::io
