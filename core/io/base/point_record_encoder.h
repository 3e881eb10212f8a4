// The writers' side of PointRecordDecoder: a list of output fields, each a
// cloud channel written as a given type, encoded as interleaved records
// (binary PLY/PCD), per-field columns (PCD binary_compressed) or text.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/common/progress.h"
#include "core/io/base/file_writer.h"
#include "core/io/base/point_record_decoder.h"

namespace asbuilt::io {

struct EncodedField {
  std::string name;
  ScalarType type = ScalarType::kFloat32;
  PointTarget target = PointTarget::kExtra;
  size_t extra_index = 0;  // kExtra: index into cloud.extra_fields()
};

class PointRecordEncoder {
 public:
  // Positions are written as global coordinates (origin + offset, in double).
  // Colours go out as uint8 (value / 257, rounded) or uint16; kPackedRgb as
  // PCL's 0x00RRGGBB bits. Extras of the same type are copied bit for bit.
  PointRecordEncoder(const PointCloud& cloud, std::vector<EncodedField> fields, bool big_endian);

  const std::vector<EncodedField>& fields() const { return fields_; }
  size_t record_size() const { return record_size_; }
  size_t field_offset(size_t j) const { return offsets_[j]; }

  // Points [begin, begin + n) as interleaved records: n * record_size() bytes.
  void EncodeRecords(size_t begin, size_t n, uint8_t* out) const;
  // Field j of points [begin, begin + n), contiguous: n * size of its type.
  void EncodeColumn(size_t j, size_t begin, size_t n, uint8_t* out) const;
  // Point i as text values separated by single spaces (no newline).
  void AppendAscii(size_t i, std::string& line) const;

 private:
  // Writes field j of point i in host order.
  void EncodeValue(size_t j, size_t i, uint8_t* out) const;

  const PointCloud& cloud_;
  std::vector<EncodedField> fields_;
  std::vector<size_t> offsets_;
  size_t record_size_ = 0;
  bool big_endian_ = false;
};

// Writes every point of `encoder`'s cloud to `out`, as text lines (ascii)
// or interleaved binary records, in batches, reporting progress of `stage`.
// kCancelled naming `path` when progress asks to stop; write errors stay in
// `out` for its Commit() to report.
Status WriteEncodedPoints(const PointRecordEncoder& encoder, size_t n, bool ascii, FileWriter& out,
                          const Progress& progress, std::string_view stage, const std::string& path);

// Colour component as 8 bit, rounded (multiples of 257 map exactly).
inline uint8_t Color16To8(uint16_t c) { return static_cast<uint8_t>((c + 128u) / 257u); }

// True when every colour of the cloud is an exact 8-bit value (a multiple of 257).
bool ColorsAre8Bit(const PointCloud& cloud);

}  // namespace asbuilt::io
