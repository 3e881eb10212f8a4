#include "core/io/las/las_point_decoder.h"

#include "core/io/base/huge_pages.h"
#include "core/io/las/las_fields.h"

namespace asbuilt::io::las {

namespace {

// LAS 1.4 scan angles count 0.006 degree steps.
constexpr double kExtendedScanAngleStep = 0.006;

template <typename T>
inline void Put(uint8_t* base, size_t i, T v) {
  std::memcpy(base + i * sizeof(T), &v, sizeof(T));
}

}  // namespace

uint8_t* LasPointDecoder::AddField(PointCloud& cloud, const LasFieldSpec& spec, size_t n,
                                   std::vector<std::string>& kept) {
  ScalarField& f = cloud.AddField(std::string(spec.name), spec.type);
  f.Reserve(n);
  AdviseHugePages(f.RawAt(0), n * f.element_size());
  f.Resize(n);
  kept.emplace_back(spec.name);
  return f.RawAt(0);
}

LasPointDecoder::LasPointDecoder(const LasPointLayout& layout,
                                 std::span<const ExtraBytesColumn> extra,
                                 const std::array<double, 3>& scale,
                                 const std::array<double, 3>& offset, PointCloud& cloud,
                                 size_t n, std::vector<std::string>& kept,
                                 std::vector<std::string>& warnings)
    : layout_(layout), scale_(scale), offset_(offset) {
  // Huge pages before the first touch: filling ~15 channels of a 10M-point
  // cloud with 4 KiB page faults costs more than decoding the records.
  cloud.Reserve(n);
  AdviseHugePages(cloud.positions());
  // Destination pointers into field data stay valid as fields are added
  // (a ScalarField moves its buffer), but reserving avoids even the moves.
  cloud.extra_fields().reserve(cloud.extra_fields().size() + std::size(kAllRecordFields) +
                               extra.size());
  cloud.intensity().reserve(n);
  AdviseHugePages(cloud.intensity());
  cloud.intensity().resize(n);
  cloud.labels().reserve(n);
  AdviseHugePages(cloud.labels());
  cloud.labels().resize(n);
  intensity_ = cloud.intensity().data();
  labels_ = cloud.labels().data();
  if (layout.rgb_offset >= 0) {
    cloud.colors().reserve(n);
    AdviseHugePages(cloud.colors());
    cloud.colors().resize(n);
    colors_ = cloud.colors().data();
  }
  if (layout.gps_offset >= 0) gps_time_ = AddField(cloud, kGpsTime, n, kept);
  return_number_ = AddField(cloud, kReturnNumber, n, kept);
  number_of_returns_ = AddField(cloud, kNumberOfReturns, n, kept);
  scan_direction_ = AddField(cloud, kScanDirectionFlag, n, kept);
  edge_ = AddField(cloud, kEdgeOfFlightLine, n, kept);
  class_flags_ = AddField(cloud, kClassificationFlags, n, kept);
  if (layout.extended) scanner_channel_ = AddField(cloud, kScannerChannel, n, kept);
  scan_angle_ = AddField(cloud, kScanAngle, n, kept);
  user_data_ = AddField(cloud, kUserData, n, kept);
  point_source_ = AddField(cloud, kPointSourceId, n, kept);
  if (layout.nir_offset >= 0) nir_ = AddField(cloud, kNir, n, kept);
  if (layout.wave_offset >= 0) {
    for (size_t k = 0; k < wave_.size(); ++k) wave_[k] = AddField(cloud, kWaveFields[k], n, kept);
  }
  SetUpExtraBytes(extra, cloud, n, kept, warnings);
}

void LasPointDecoder::SetUpExtraBytes(std::span<const ExtraBytesColumn> extra, PointCloud& cloud,
                                      size_t n, std::vector<std::string>& kept,
                                      std::vector<std::string>& warnings) {
  // Normals, curvature and object ids written by WriteLas come back as channels.
  int normal_columns = 0;
  for (const auto& c : extra) {
    for (const auto& name : kNormalNames) normal_columns += c.name == name;
  }
  const bool normals = normal_columns == 3;
  if (normals) cloud.normals().resize(n);
  for (const auto& c : extra) {
    ExtraSink sink{c, {}, false};
    int normal_axis = -1;
    for (int k = 0; k < 3; ++k) {
      if (normals && c.name == kNormalNames[k]) normal_axis = k;
    }
    if (normal_axis >= 0) {
      sink.dst = {reinterpret_cast<uint8_t*>(cloud.normals().data()) + 4 * normal_axis, 12,
                  ScalarType::kFloat32};
    } else if (c.name == kCurvatureName && !cloud.has_curvature()) {
      cloud.curvature().resize(n);
      sink.dst = {reinterpret_cast<uint8_t*>(cloud.curvature().data()), 4, ScalarType::kFloat32};
    } else if (c.name == kObjectIdName && !cloud.has_object_ids()) {
      cloud.object_ids().resize(n);
      sink.dst = {reinterpret_cast<uint8_t*>(cloud.object_ids().data()), 4, ScalarType::kInt32};
    } else {
      std::string name = c.name.empty() ? "extra_" + std::to_string(extra_.size()) : c.name;
      if (cloud.FindField(name) != nullptr) {
        warnings.push_back("extra bytes \"" + name + "\" clash with a field of that name; kept as \"" +
                           name + "_extra\"");
        name += "_extra";
      }
      if (cloud.FindField(name) != nullptr) continue;
      ScalarField& f = cloud.AddField(name, c.field_type());
      f.Resize(n);
      kept.push_back(name);
      sink.dst = {f.RawAt(0), f.element_size(), f.type()};
    }
    sink.raw_copy = !c.scaled && sink.dst.type == c.stored_type;
    extra_.push_back(std::move(sink));
  }
}

void LasPointDecoder::DecodeAttributes(const uint8_t* records, size_t first, size_t n) const {
  const size_t length = layout_.record_length;
  for (size_t k = 0; k < n; ++k) {
    const uint8_t* r = records + k * length;
    const size_t i = first + k;
    intensity_[i] = LoadLE<uint16_t>(r + 12);
    if (layout_.extended) {
      DecodeExtendedCore(r, i);
    } else {
      DecodeLegacyCore(r, i);
    }
    DecodeOptionalParts(r, i);
    if (!extra_.empty()) DecodeExtra(r, i);
  }
}

void LasPointDecoder::DecodeLegacyCore(const uint8_t* r, size_t i) const {
  const uint8_t returns = r[14];
  return_number_[i] = returns & 0x07;
  number_of_returns_[i] = (returns >> 3) & 0x07;
  scan_direction_[i] = (returns >> 6) & 1;
  edge_[i] = returns >> 7;
  const uint8_t classification = r[15];
  labels_[i] = classification & 0x1F;
  class_flags_[i] = classification >> 5;  // synthetic, key-point, withheld
  Put<float>(scan_angle_, i, static_cast<float>(static_cast<int8_t>(r[16])));
  user_data_[i] = r[17];
  Put<uint16_t>(point_source_, i, LoadLE<uint16_t>(r + 18));
}

void LasPointDecoder::DecodeExtendedCore(const uint8_t* r, size_t i) const {
  const uint8_t returns = r[14];
  return_number_[i] = returns & 0x0F;
  number_of_returns_[i] = returns >> 4;
  const uint8_t flags = r[15];
  class_flags_[i] = flags & 0x0F;
  scanner_channel_[i] = (flags >> 4) & 0x03;
  scan_direction_[i] = (flags >> 6) & 1;
  edge_[i] = flags >> 7;
  labels_[i] = r[16];
  user_data_[i] = r[17];
  Put<float>(scan_angle_, i,
             static_cast<float>(LoadLE<int16_t>(r + 18) * kExtendedScanAngleStep));
  Put<uint16_t>(point_source_, i, LoadLE<uint16_t>(r + 20));
}

void LasPointDecoder::DecodeOptionalParts(const uint8_t* r, size_t i) const {
  if (gps_time_) Put<double>(gps_time_, i, LoadLE<double>(r + layout_.gps_offset));
  if (colors_) {
    const uint8_t* c = r + layout_.rgb_offset;
    colors_[i] = {LoadLE<uint16_t>(c), LoadLE<uint16_t>(c + 2), LoadLE<uint16_t>(c + 4)};
  }
  if (nir_) Put<uint16_t>(nir_, i, LoadLE<uint16_t>(r + layout_.nir_offset));
  if (wave_[0]) {
    const uint8_t* w = r + layout_.wave_offset;
    wave_[0][i] = w[0];
    Put<uint64_t>(wave_[1], i, LoadLE<uint64_t>(w + 1));
    Put<uint32_t>(wave_[2], i, LoadLE<uint32_t>(w + 9));
    for (int k = 0; k < 4; ++k) Put<float>(wave_[3 + k], i, LoadLE<float>(w + 13 + 4 * k));
  }
}

void LasPointDecoder::DecodeExtra(const uint8_t* r, size_t i) const {
  for (const auto& s : extra_) {
    const uint8_t* src = r + s.column.record_offset;
    const size_t size = ScalarTypeSize(s.column.stored_type);
    if (s.raw_copy) {
      CopyLittleEndian(s.dst.at(i), src, size);
      continue;
    }
    uint8_t host[8];
    CopyLittleEndian(host, src, size);
    double v = LoadHost(host, s.column.stored_type);
    if (s.column.scaled) v = v * s.column.scale + s.column.offset;
    StoreHost(s.dst.at(i), s.dst.type, v);
  }
}

}  // namespace asbuilt::io::las
