// Turns fixed-layout binary point records into PointCloud channels. Shared by
// the PLY and PCD readers: both describe a point as typed scalar values at
// known byte positions (interleaved records, or per-field columns in PCD's
// binary_compressed), so one decoder serves binary, big-endian, columnar and
// (after tokens are parsed into packed records) ascii data.
//
// Speed: the type of a field is dispatched once per batch, not per value; the
// inner loops are plain strided loads specialised per (type, endianness).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/io/base/file_reader.h"
#include "core/io/base/local_frame_builder.h"
#include "core/io/base/read_options.h"

namespace asbuilt::io {

// Where a file's per-point value goes in the PointCloud.
enum class PointTarget : uint8_t {
  kX, kY, kZ,
  kNormalX, kNormalY, kNormalZ,
  kRed, kGreen, kBlue,  // one colour component each
  kPackedRgb,           // PCL's rgb/rgba: 0x00RRGGBB in the bits of a 4-byte value
  kIntensity, kCurvature, kLabel, kObjectId,
  kExtra,               // kept as a ScalarField of the file's own type
};

struct DecodedField {
  ScalarType type = ScalarType::kFloat32;
  PointTarget target = PointTarget::kExtra;
  std::string extra_name;  // kExtra only
};

// The values of one field in a batch: element i starts at base + i * stride.
struct ColumnView {
  const uint8_t* base = nullptr;
  size_t stride = 0;
};

// Where point i of a batch lies in the file, for error messages.
struct BatchLocation {
  uint64_t first_index = 0;    // file index of the batch's first point
  uint64_t first_offset = 0;   // byte offset of the first point
  uint64_t offset_stride = 0;  // bytes per point; 0 when points have no own offset
  std::span<const uint64_t> offsets;  // per point (ascii lines); overrides the above
  uint64_t OffsetOf(size_t i) const {
    return offsets.empty() ? first_offset + i * offset_stride : offsets[i];
  }
};

struct DecoderOptions {
  NonFinitePolicy non_finite = NonFinitePolicy::kError;
  // PCD organized clouds: NaN marks "no return"; such points are always dropped.
  bool nan_means_no_return = false;
  bool big_endian = false;
};

class PointRecordDecoder {
 public:
  // `cloud` must be empty; channels are created for the targets in `fields`,
  // which must contain kX, kY and kZ exactly once (callers check that first).
  PointRecordDecoder(PointCloud& cloud, std::vector<DecodedField> fields, DecoderOptions options,
                     const FileReader& reader);

  // Reserves every channel for `points` points (already checked against the file size).
  void Reserve(size_t points);

  // Decodes n points; columns[j] holds the values of fields[j].
  Status Decode(std::span<const ColumnView> columns, size_t n, const BatchLocation& where);

  const std::vector<DecodedField>& fields() const { return fields_; }
  uint64_t dropped() const { return dropped_; }
  // Names of the extra fields created, in field order.
  std::vector<std::string> ExtraNames() const;

 private:
  Status DecodePositions(std::span<const ColumnView> columns, size_t n, const BatchLocation& where);
  void DecodeChannel(size_t field, const ColumnView& column, size_t base, size_t n);
  void ResizeChannels(size_t n);
  void CompactChannels(size_t base, size_t n);

  PointCloud& cloud_;
  std::vector<DecodedField> fields_;
  std::vector<size_t> extra_index_;  // per field: index into cloud.extra_fields() (kExtra)
  DecoderOptions options_;
  const FileReader& reader_;
  LocalFrameBuilder builder_;
  size_t position_field_[3] = {0, 0, 0};
  bool has_normals_ = false, has_colors_ = false, has_intensity_ = false;
  bool has_curvature_ = false, has_labels_ = false, has_object_ids_ = false;
  std::vector<double> xyz_[3];   // batch scratch
  std::vector<uint8_t> keep_;    // batch scratch: 1 = point kept
  uint64_t dropped_ = 0;
};

}  // namespace asbuilt::io
