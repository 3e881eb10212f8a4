#include "core/io/base/point_record_encoder.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "core/io/base/ascii_values.h"

namespace asbuilt::io {
namespace {

template <typename T>
void StoreAs(uint8_t* out, T v) {
  std::memcpy(out, &v, sizeof(T));
}

template <typename I>
I SaturatingInteger(double v) {
  if (std::isnan(v)) return I{0};
  if (v <= static_cast<double>(std::numeric_limits<I>::min())) return std::numeric_limits<I>::min();
  if (v >= static_cast<double>(std::numeric_limits<I>::max())) return std::numeric_limits<I>::max();
  return static_cast<I>(v);
}

// Stores a number as `type` (out-of-range integers saturate; never UB).
void StoreNumber(ScalarType type, double v, uint8_t* out) {
  switch (type) {
    case ScalarType::kInt8: StoreAs(out, SaturatingInteger<int8_t>(v)); break;
    case ScalarType::kUInt8: StoreAs(out, SaturatingInteger<uint8_t>(v)); break;
    case ScalarType::kInt16: StoreAs(out, SaturatingInteger<int16_t>(v)); break;
    case ScalarType::kUInt16: StoreAs(out, SaturatingInteger<uint16_t>(v)); break;
    case ScalarType::kInt32: StoreAs(out, SaturatingInteger<int32_t>(v)); break;
    case ScalarType::kUInt32: StoreAs(out, SaturatingInteger<uint32_t>(v)); break;
    case ScalarType::kInt64: StoreAs(out, SaturatingInteger<int64_t>(v)); break;
    case ScalarType::kUInt64: StoreAs(out, SaturatingInteger<uint64_t>(v)); break;
    case ScalarType::kFloat32: StoreAs(out, static_cast<float>(v)); break;
    case ScalarType::kFloat64: StoreAs(out, v); break;
  }
}

void SwapBytes(uint8_t* p, size_t n) { std::reverse(p, p + n); }

}  // namespace

bool ColorsAre8Bit(const PointCloud& cloud) {
  return std::all_of(cloud.colors().begin(), cloud.colors().end(), [](const Rgb16& c) {
    return c.r % 257 == 0 && c.g % 257 == 0 && c.b % 257 == 0;
  });
}

PointRecordEncoder::PointRecordEncoder(const PointCloud& cloud, std::vector<EncodedField> fields,
                                       bool big_endian)
    : cloud_(cloud), fields_(std::move(fields)), big_endian_(big_endian) {
  for (const auto& f : fields_) {
    offsets_.push_back(record_size_);
    record_size_ += ScalarTypeSize(f.type);
  }
}

void PointRecordEncoder::EncodeValue(size_t j, size_t i, uint8_t* out) const {
  const EncodedField& f = fields_[j];
  switch (f.target) {
    case PointTarget::kX:
    case PointTarget::kY:
    case PointTarget::kZ: {
      const int k = static_cast<int>(f.target) - static_cast<int>(PointTarget::kX);
      StoreNumber(f.type, cloud_.origin()[k] + static_cast<double>(cloud_.positions()[i][k]), out);
      return;
    }
    case PointTarget::kNormalX:
    case PointTarget::kNormalY:
    case PointTarget::kNormalZ: {
      const int k = static_cast<int>(f.target) - static_cast<int>(PointTarget::kNormalX);
      StoreNumber(f.type, cloud_.normals()[i][k], out);
      return;
    }
    case PointTarget::kRed:
    case PointTarget::kGreen:
    case PointTarget::kBlue: {
      const Rgb16& c = cloud_.colors()[i];
      const uint16_t v = f.target == PointTarget::kRed ? c.r : f.target == PointTarget::kGreen ? c.g : c.b;
      if (f.type == ScalarType::kUInt8) {
        StoreAs(out, Color16To8(v));
      } else {
        StoreNumber(f.type, v, out);
      }
      return;
    }
    case PointTarget::kPackedRgb: {
      const Rgb16& c = cloud_.colors()[i];
      const uint32_t bits = (uint32_t{Color16To8(c.r)} << 16) | (uint32_t{Color16To8(c.g)} << 8) |
                            uint32_t{Color16To8(c.b)};
      StoreAs(out, bits);  // the same 4 bytes whether the field says F 4 or U 4
      return;
    }
    case PointTarget::kIntensity: StoreNumber(f.type, cloud_.intensity()[i], out); return;
    case PointTarget::kCurvature: StoreNumber(f.type, cloud_.curvature()[i], out); return;
    case PointTarget::kLabel:
    case PointTarget::kObjectId: {
      const int32_t v = f.target == PointTarget::kLabel ? cloud_.labels()[i] : cloud_.object_ids()[i];
      if (ScalarTypeSize(f.type) == 4 && f.type != ScalarType::kFloat32) {
        StoreAs(out, v);  // int32 or uint32: same bits, so -1 survives as 0xFFFFFFFF
      } else {
        StoreNumber(f.type, v, out);
      }
      return;
    }
    case PointTarget::kExtra: {
      const ScalarField& src = cloud_.extra_fields()[f.extra_index];
      if (src.type() == f.type) {
        std::memcpy(out, src.RawAt(i), src.element_size());
      } else {
        StoreNumber(f.type, src.Get(i), out);
      }
      return;
    }
  }
}

void PointRecordEncoder::EncodeRecords(size_t begin, size_t n, uint8_t* out) const {
  for (size_t i = 0; i < n; ++i) {
    uint8_t* rec = out + i * record_size_;
    for (size_t j = 0; j < fields_.size(); ++j) {
      EncodeValue(j, begin + i, rec + offsets_[j]);
      if (big_endian_) SwapBytes(rec + offsets_[j], ScalarTypeSize(fields_[j].type));
    }
  }
}

void PointRecordEncoder::EncodeColumn(size_t j, size_t begin, size_t n, uint8_t* out) const {
  const size_t size = ScalarTypeSize(fields_[j].type);
  for (size_t i = 0; i < n; ++i) {
    EncodeValue(j, begin + i, out + i * size);
    if (big_endian_) SwapBytes(out + i * size, size);
  }
}

void PointRecordEncoder::AppendAscii(size_t i, std::string& line) const {
  uint8_t raw[8];
  for (size_t j = 0; j < fields_.size(); ++j) {
    if (j > 0) line.push_back(' ');
    EncodeValue(j, i, raw);
    // PCL writes packed rgb in ascii as the integer of its bits (a float
    // printed as text would lose them); its reader expects the same.
    const ScalarType type =
        fields_[j].target == PointTarget::kPackedRgb ? ScalarType::kUInt32 : fields_[j].type;
    AppendAsciiValue(line, type, raw);
  }
}

Status WriteEncodedPoints(const PointRecordEncoder& encoder, size_t n, bool ascii, FileWriter& out,
                          const Progress& progress, std::string_view stage, const std::string& path) {
  constexpr size_t kBatchPoints = 16384;
  std::vector<uint8_t> records;
  std::string text;
  for (size_t begin = 0; begin < n && !out.failed(); begin += kBatchPoints) {
    const size_t count = std::min(kBatchPoints, n - begin);
    if (ascii) {
      text.clear();
      for (size_t i = begin; i < begin + count; ++i) {
        encoder.AppendAscii(i, text);
        text.push_back('\n');
      }
      out.Write(text);
    } else {
      records.resize(count * encoder.record_size());
      encoder.EncodeRecords(begin, count, records.data());
      out.Write(records.data(), records.size());
    }
    if (!progress.Update(stage, static_cast<double>(begin + count) / static_cast<double>(n))) {
      return MakeError(ErrorCode::kCancelled, path + ": writing cancelled");
    }
  }
  return Status::Ok();
}

}  // namespace asbuilt::io
