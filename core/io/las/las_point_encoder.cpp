#include "core/io/las/las_point_encoder.h"

#include <cstring>

#include "core/io/las/las_fields.h"

namespace asbuilt::io::las {

namespace {
constexpr double kExtendedScanAngleStep = 0.006;
}  // namespace

LasPointEncoder::FieldSource LasPointEncoder::Source(const LasFieldSpec& spec) const {
  FieldSource s;
  s.field = cloud_.FindField(spec.name);
  s.raw = s.field != nullptr && s.field->type() == spec.type;
  return s;
}

LasPointEncoder::LasPointEncoder(const LasPointLayout& layout, const PointCloud& cloud,
                                 std::vector<ExtraBytesSource> extra,
                                 const std::array<double, 3>& scale,
                                 const std::array<double, 3>& offset)
    : layout_(layout), cloud_(cloud), extra_(std::move(extra)), scale_(scale) {
  for (int a = 0; a < 3; ++a) shift_[a] = cloud.origin()[a] - offset[a];
  gps_time_ = Source(kGpsTime);
  return_number_ = Source(kReturnNumber);
  number_of_returns_ = Source(kNumberOfReturns);
  scan_direction_ = Source(kScanDirectionFlag);
  edge_ = Source(kEdgeOfFlightLine);
  class_flags_ = Source(kClassificationFlags);
  scanner_channel_ = Source(kScannerChannel);
  scan_angle_ = Source(kScanAngle);
  user_data_ = Source(kUserData);
  point_source_ = Source(kPointSourceId);
  nir_ = Source(kNir);
  for (size_t k = 0; k < wave_.size(); ++k) wave_[k] = Source(kWaveFields[k]);
}

std::array<int32_t, 3> LasPointEncoder::Quantize(size_t i) const {
  const Eigen::Vector3f& p = cloud_.positions()[i];
  std::array<int32_t, 3> q{};
  for (int a = 0; a < 3; ++a) {
    q[a] = RoundClamp<int32_t>((static_cast<double>(p[a]) + shift_[a]) / scale_[a]);
  }
  return q;
}

void LasPointEncoder::Encode(size_t first, size_t n, uint8_t* out) const {
  const size_t length = layout_.record_length;
  std::memset(out, 0, n * length);
  for (size_t k = 0; k < n; ++k) {
    const size_t i = first + k;
    uint8_t* r = out + k * length;
    const auto q = Quantize(i);
    StoreLE<int32_t>(r, q[0]);
    StoreLE<int32_t>(r + 4, q[1]);
    StoreLE<int32_t>(r + 8, q[2]);
    if (cloud_.has_intensity()) StoreLE<uint16_t>(r + 12, RoundClamp<uint16_t>(cloud_.intensity()[i]));
    if (layout_.extended) {
      EncodeExtendedCore(i, r);
    } else {
      EncodeLegacyCore(i, r);
    }
    EncodeOptionalParts(i, r);
    size_t at = layout_.standard_length;
    for (const auto& e : extra_) {
      const size_t size = ScalarTypeSize(e.type);
      CopyLittleEndian(r + at, e.base + i * e.stride, size);
      at += size;
    }
  }
}

namespace {
int32_t Label(const PointCloud& cloud, size_t i) {
  return cloud.has_labels() ? std::max<int32_t>(cloud.labels()[i], 0) : 0;
}
}  // namespace

void LasPointEncoder::EncodeLegacyCore(size_t i, uint8_t* r) const {
  const uint8_t rn = std::min<uint8_t>(return_number_.Get<uint8_t>(i, 1), 7);
  const uint8_t nr = std::min<uint8_t>(number_of_returns_.Get<uint8_t>(i, 1), 7);
  r[14] = static_cast<uint8_t>(rn | (nr << 3) | ((scan_direction_.Get<uint8_t>(i, 0) & 1) << 6) |
                               ((edge_.Get<uint8_t>(i, 0) & 1) << 7));
  r[15] = static_cast<uint8_t>((std::min<int32_t>(Label(cloud_, i), 31)) |
                               ((class_flags_.Get<uint8_t>(i, 0) & 0x07) << 5));
  r[16] = static_cast<uint8_t>(RoundClamp<int8_t>(scan_angle_.Get<float>(i, 0.0f)));
  r[17] = user_data_.Get<uint8_t>(i, 0);
  StoreLE<uint16_t>(r + 18, point_source_.Get<uint16_t>(i, 0));
}

void LasPointEncoder::EncodeExtendedCore(size_t i, uint8_t* r) const {
  const uint8_t rn = std::min<uint8_t>(return_number_.Get<uint8_t>(i, 1), 15);
  const uint8_t nr = std::min<uint8_t>(number_of_returns_.Get<uint8_t>(i, 1), 15);
  r[14] = static_cast<uint8_t>(rn | (nr << 4));
  r[15] = static_cast<uint8_t>((class_flags_.Get<uint8_t>(i, 0) & 0x0F) |
                               ((scanner_channel_.Get<uint8_t>(i, 0) & 0x03) << 4) |
                               ((scan_direction_.Get<uint8_t>(i, 0) & 1) << 6) |
                               ((edge_.Get<uint8_t>(i, 0) & 1) << 7));
  r[16] = static_cast<uint8_t>(std::min<int32_t>(Label(cloud_, i), 255));
  r[17] = user_data_.Get<uint8_t>(i, 0);
  StoreLE<int16_t>(r + 18, RoundClamp<int16_t>(scan_angle_.Get<float>(i, 0.0f) /
                                               kExtendedScanAngleStep));
  StoreLE<uint16_t>(r + 20, point_source_.Get<uint16_t>(i, 0));
}

void LasPointEncoder::EncodeOptionalParts(size_t i, uint8_t* r) const {
  if (layout_.gps_offset >= 0) StoreLE<double>(r + layout_.gps_offset, gps_time_.Get<double>(i, 0.0));
  if (layout_.rgb_offset >= 0 && cloud_.has_colors()) {
    const Rgb16& c = cloud_.colors()[i];
    uint8_t* p = r + layout_.rgb_offset;
    StoreLE<uint16_t>(p, c.r);
    StoreLE<uint16_t>(p + 2, c.g);
    StoreLE<uint16_t>(p + 4, c.b);
  }
  if (layout_.nir_offset >= 0) StoreLE<uint16_t>(r + layout_.nir_offset, nir_.Get<uint16_t>(i, 0));
  if (layout_.wave_offset >= 0) {
    uint8_t* w = r + layout_.wave_offset;
    w[0] = wave_[0].Get<uint8_t>(i, 0);
    StoreLE<uint64_t>(w + 1, wave_[1].Get<uint64_t>(i, 0));
    StoreLE<uint32_t>(w + 9, wave_[2].Get<uint32_t>(i, 0));
    for (int k = 0; k < 4; ++k) StoreLE<float>(w + 13 + 4 * k, wave_[3 + k].Get<float>(i, 0.0f));
  }
}

}  // namespace asbuilt::io::las
