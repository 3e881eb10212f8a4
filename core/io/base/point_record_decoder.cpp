#include "core/io/base/point_record_decoder.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <type_traits>

#include "core/io/base/endian.h"
#include "core/io/base/huge_pages.h"

namespace asbuilt::io {
namespace {

// Calls fn(i, value) for the n values of a column, value in the file's own
// type. The switch runs once per batch; each case is a tight strided loop.
template <typename T, typename Fn>
void LoopColumn(const ColumnView& col, size_t n, bool big_endian, Fn& fn) {
  const uint8_t* p = col.base;
  if (big_endian) {
    for (size_t i = 0; i < n; ++i, p += col.stride) fn(i, LoadBE<T>(p));
  } else {
    for (size_t i = 0; i < n; ++i, p += col.stride) fn(i, LoadLE<T>(p));
  }
}

template <typename Fn>
void ForEachValue(ScalarType type, const ColumnView& col, size_t n, bool big_endian, Fn&& fn) {
  switch (type) {
    case ScalarType::kInt8: LoopColumn<int8_t>(col, n, big_endian, fn); break;
    case ScalarType::kUInt8: LoopColumn<uint8_t>(col, n, big_endian, fn); break;
    case ScalarType::kInt16: LoopColumn<int16_t>(col, n, big_endian, fn); break;
    case ScalarType::kUInt16: LoopColumn<uint16_t>(col, n, big_endian, fn); break;
    case ScalarType::kInt32: LoopColumn<int32_t>(col, n, big_endian, fn); break;
    case ScalarType::kUInt32: LoopColumn<uint32_t>(col, n, big_endian, fn); break;
    case ScalarType::kInt64: LoopColumn<int64_t>(col, n, big_endian, fn); break;
    case ScalarType::kUInt64: LoopColumn<uint64_t>(col, n, big_endian, fn); break;
    case ScalarType::kFloat32: LoopColumn<float>(col, n, big_endian, fn); break;
    case ScalarType::kFloat64: LoopColumn<double>(col, n, big_endian, fn); break;
  }
}

// 8-bit colours scale to 16 bit by *257 (255 -> 65535, as LAS does); 16-bit
// values are kept; floats are the 0..1 convention.
template <typename T>
uint16_t ToColor16(T v) {
  if constexpr (std::is_floating_point_v<T>) {
    if (!(v > 0)) return 0;  // also NaN
    if (v >= 1) return 65535;
    return static_cast<uint16_t>(std::lround(static_cast<double>(v) * 65535.0));
  } else if constexpr (sizeof(T) == 1) {
    return static_cast<uint16_t>(static_cast<uint8_t>(v) * 257);
  } else if constexpr (sizeof(T) == 2) {
    return static_cast<uint16_t>(v);
  } else {
    if constexpr (std::is_signed_v<T>) {
      if (v < 0) return 0;
    }
    return v > T{65535} ? uint16_t{65535} : static_cast<uint16_t>(v);
  }
}

// 32-bit integers keep their bit pattern, so a label of -1 written as PCD's
// U 4 (0xFFFFFFFF) reads back as -1; wider integers and floats saturate.
template <typename T>
int32_t ToInt32(T v) {
  constexpr auto kMin = std::numeric_limits<int32_t>::min();
  constexpr auto kMax = std::numeric_limits<int32_t>::max();
  if constexpr (std::is_floating_point_v<T>) {
    if (std::isnan(v)) return -1;
    if (v >= static_cast<T>(kMax)) return kMax;
    if (v <= static_cast<T>(kMin)) return kMin;
    return static_cast<int32_t>(v);
  } else if constexpr (sizeof(T) <= 4) {
    return static_cast<int32_t>(v);
  } else if constexpr (std::is_signed_v<T>) {
    return static_cast<int32_t>(std::clamp<T>(v, kMin, kMax));
  } else {
    return v > static_cast<T>(kMax) ? kMax : static_cast<int32_t>(v);
  }
}

uint16_t Color8To16(uint32_t c) { return static_cast<uint16_t>((c & 0xFFu) * 257u); }

template <typename V>
void CompactVector(V& v, size_t base, size_t n, const std::vector<uint8_t>& keep) {
  size_t w = base;
  for (size_t i = 0; i < n; ++i) {
    if (keep[i]) v[w++] = v[base + i];
  }
  v.resize(w);
}

void CompactField(ScalarField& f, size_t base, size_t n, const std::vector<uint8_t>& keep) {
  const size_t es = f.element_size();
  size_t w = base;
  for (size_t i = 0; i < n; ++i) {
    if (!keep[i]) continue;
    if (w != base + i) std::memcpy(f.RawAt(w), f.RawAt(base + i), es);
    ++w;
  }
  f.Resize(w);
}

}  // namespace

PointRecordDecoder::PointRecordDecoder(PointCloud& cloud, std::vector<DecodedField> fields,
                                       DecoderOptions options, const FileReader& reader)
    : cloud_(cloud),
      fields_(std::move(fields)),
      extra_index_(fields_.size(), 0),
      options_(options),
      reader_(reader),
      builder_(cloud) {
  for (size_t j = 0; j < fields_.size(); ++j) {
    switch (fields_[j].target) {
      case PointTarget::kX: position_field_[0] = j; break;
      case PointTarget::kY: position_field_[1] = j; break;
      case PointTarget::kZ: position_field_[2] = j; break;
      case PointTarget::kNormalX:
      case PointTarget::kNormalY:
      case PointTarget::kNormalZ: has_normals_ = true; break;
      case PointTarget::kRed:
      case PointTarget::kGreen:
      case PointTarget::kBlue:
      case PointTarget::kPackedRgb: has_colors_ = true; break;
      case PointTarget::kIntensity: has_intensity_ = true; break;
      case PointTarget::kCurvature: has_curvature_ = true; break;
      case PointTarget::kLabel: has_labels_ = true; break;
      case PointTarget::kObjectId: has_object_ids_ = true; break;
      case PointTarget::kExtra:
        extra_index_[j] = cloud_.extra_fields().size();
        cloud_.AddField(fields_[j].extra_name, fields_[j].type);
        break;
    }
  }
}

std::vector<std::string> PointRecordDecoder::ExtraNames() const {
  std::vector<std::string> names;
  for (const auto& f : fields_) {
    if (f.target == PointTarget::kExtra) names.push_back(f.extra_name);
  }
  return names;
}

void PointRecordDecoder::Reserve(size_t points) {
  cloud_.positions().reserve(points);
  if (has_normals_) cloud_.normals().reserve(points);
  if (has_colors_) cloud_.colors().reserve(points);
  if (has_intensity_) cloud_.intensity().reserve(points);
  if (has_curvature_) cloud_.curvature().reserve(points);
  if (has_labels_) cloud_.labels().reserve(points);
  if (has_object_ids_) cloud_.object_ids().reserve(points);
  for (auto& f : cloud_.extra_fields()) f.Reserve(points);
  AdviseHugePages(cloud_.positions());
  if (has_normals_) AdviseHugePages(cloud_.normals());
  if (has_colors_) AdviseHugePages(cloud_.colors());
  if (has_intensity_) AdviseHugePages(cloud_.intensity());
  if (has_curvature_) AdviseHugePages(cloud_.curvature());
  if (has_labels_) AdviseHugePages(cloud_.labels());
  if (has_object_ids_) AdviseHugePages(cloud_.object_ids());
}

void PointRecordDecoder::ResizeChannels(size_t n) {
  if (has_normals_) cloud_.normals().resize(n, Eigen::Vector3f::Zero());
  if (has_colors_) cloud_.colors().resize(n);
  if (has_intensity_) cloud_.intensity().resize(n);
  if (has_curvature_) cloud_.curvature().resize(n);
  if (has_labels_) cloud_.labels().resize(n);
  if (has_object_ids_) cloud_.object_ids().resize(n);
  for (auto& f : cloud_.extra_fields()) f.Resize(n);
}

void PointRecordDecoder::CompactChannels(size_t base, size_t n) {
  if (has_normals_) CompactVector(cloud_.normals(), base, n, keep_);
  if (has_colors_) CompactVector(cloud_.colors(), base, n, keep_);
  if (has_intensity_) CompactVector(cloud_.intensity(), base, n, keep_);
  if (has_curvature_) CompactVector(cloud_.curvature(), base, n, keep_);
  if (has_labels_) CompactVector(cloud_.labels(), base, n, keep_);
  if (has_object_ids_) CompactVector(cloud_.object_ids(), base, n, keep_);
  for (auto& f : cloud_.extra_fields()) CompactField(f, base, n, keep_);
}

Status PointRecordDecoder::DecodePositions(std::span<const ColumnView> columns, size_t n,
                                           const BatchLocation& where) {
  for (int k = 0; k < 3; ++k) {
    xyz_[k].resize(n);
    double* out = xyz_[k].data();
    const size_t j = position_field_[k];
    ForEachValue(fields_[j].type, columns[j], n, options_.big_endian,
                 [out](size_t i, auto v) { out[i] = static_cast<double>(v); });
  }
  keep_.assign(n, 1);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p(xyz_[0][i], xyz_[1][i], xyz_[2][i]);
    if (!p.allFinite()) {
      const bool no_return = options_.nan_means_no_return && p.hasNaN();
      if (no_return || options_.non_finite == NonFinitePolicy::kDrop) {
        keep_[i] = 0;
        ++dropped_;
        continue;
      }
      std::ostringstream msg;
      msg << "point " << where.first_index + i << ": coordinate is not finite (" << p.x() << ", "
          << p.y() << ", " << p.z() << "); read with non_finite = kDrop to skip such points";
      return reader_.ErrorAt(where.OffsetOf(i), msg.str());
    }
    if (Status s = builder_.Add(p, reader_, where.OffsetOf(i)); !s.ok()) return s;
  }
  return Status::Ok();
}

void PointRecordDecoder::DecodeChannel(size_t j, const ColumnView& col, size_t base, size_t n) {
  const DecodedField& f = fields_[j];
  const bool be = options_.big_endian;
  switch (f.target) {
    case PointTarget::kX:
    case PointTarget::kY:
    case PointTarget::kZ: return;  // done by DecodePositions
    case PointTarget::kNormalX:
    case PointTarget::kNormalY:
    case PointTarget::kNormalZ: {
      Eigen::Vector3f* out = cloud_.normals().data() + base;
      const int k = static_cast<int>(f.target) - static_cast<int>(PointTarget::kNormalX);
      ForEachValue(f.type, col, n, be, [out, k](size_t i, auto v) {
        out[i][k] = static_cast<float>(v);
      });
      return;
    }
    case PointTarget::kRed:
    case PointTarget::kGreen:
    case PointTarget::kBlue: {
      Rgb16* out = cloud_.colors().data() + base;
      uint16_t Rgb16::*member = f.target == PointTarget::kRed     ? &Rgb16::r
                                : f.target == PointTarget::kGreen ? &Rgb16::g
                                                                  : &Rgb16::b;
      ForEachValue(f.type, col, n, be, [out, member](size_t i, auto v) {
        out[i].*member = ToColor16(v);
      });
      return;
    }
    case PointTarget::kPackedRgb: {
      Rgb16* out = cloud_.colors().data() + base;
      ForEachValue(f.type, col, n, be, [out](size_t i, auto v) {
        uint32_t bits = 0;
        if constexpr (sizeof(v) == 4) std::memcpy(&bits, &v, 4);
        out[i] = Rgb16{Color8To16(bits >> 16), Color8To16(bits >> 8), Color8To16(bits)};
      });
      return;
    }
    case PointTarget::kIntensity:
    case PointTarget::kCurvature: {
      float* out = (f.target == PointTarget::kIntensity ? cloud_.intensity().data()
                                                        : cloud_.curvature().data()) + base;
      ForEachValue(f.type, col, n, be, [out](size_t i, auto v) { out[i] = static_cast<float>(v); });
      return;
    }
    case PointTarget::kLabel:
    case PointTarget::kObjectId: {
      int32_t* out = (f.target == PointTarget::kLabel ? cloud_.labels().data()
                                                      : cloud_.object_ids().data()) + base;
      ForEachValue(f.type, col, n, be, [out](size_t i, auto v) { out[i] = ToInt32(v); });
      return;
    }
    case PointTarget::kExtra: {
      uint8_t* out = cloud_.extra_fields()[extra_index_[j]].RawAt(base);
      ForEachValue(f.type, col, n, be, [out](size_t i, auto v) {
        std::memcpy(out + i * sizeof(v), &v, sizeof(v));  // host order, as ScalarField keeps it
      });
      return;
    }
  }
}

Status PointRecordDecoder::Decode(std::span<const ColumnView> columns, size_t n,
                                  const BatchLocation& where) {
  const size_t base = cloud_.size();
  if (Status s = DecodePositions(columns, n, where); !s.ok()) {
    // Leave the channels consistent with the positions already added.
    ResizeChannels(cloud_.size());
    return s;
  }
  ResizeChannels(base + n);
  for (size_t j = 0; j < fields_.size(); ++j) DecodeChannel(j, columns[j], base, n);
  if (cloud_.size() != base + n) CompactChannels(base, n);
  return Status::Ok();
}

}  // namespace asbuilt::io
