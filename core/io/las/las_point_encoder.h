// Encodes a PointCloud's points as LAS point records of one layout.
//
// Channel -> field: positions -> X/Y/Z quantized as round((global - offset)
// / scale); intensity -> uint16 (rounded, clamped to 0-65535, NaN -> 0);
// labels -> classification (-1 -> 0 "never classified"; formats 0-5 keep the
// low 5 bits); colors -> RGB. Record fields come from the las_fields.h
// extra fields when present, converted (rounded, clamped) when their type
// differs; absent ones are 0, except return number and number of returns,
// which default to 1 (a single return). Extra bytes follow the standard
// record in the order given.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/io/las/las_fields.h"
#include "core/io/las/las_point_layout.h"
#include "core/io/las/las_scalar_io.h"

namespace asbuilt::io::las {

// Values for one extra-bytes column: a field or one component of a channel.
struct ExtraBytesSource {
  std::string name;
  const uint8_t* base = nullptr;
  size_t stride = 0;
  ScalarType type = ScalarType::kFloat32;
};

class LasPointEncoder {
 public:
  LasPointEncoder(const LasPointLayout& layout, const PointCloud& cloud,
                  std::vector<ExtraBytesSource> extra, const std::array<double, 3>& scale,
                  const std::array<double, 3>& offset);

  // The stored integer coordinates of point i.
  std::array<int32_t, 3> Quantize(size_t i) const;
  // Writes points first .. first + n - 1 as n records of layout.record_length.
  void Encode(size_t first, size_t n, uint8_t* out) const;

 private:
  struct FieldSource {
    const ScalarField* field = nullptr;
    bool raw = false;  // stored in exactly the type the record needs
    template <typename T>
    T Get(size_t i, T fallback) const {
      if (field == nullptr) return fallback;
      if (raw) {
        T v;
        std::memcpy(&v, field->RawAt(i), sizeof(T));
        return v;
      }
      return RoundClamp<T>(field->Get(i));
    }
  };
  FieldSource Source(const LasFieldSpec& spec) const;
  void EncodeLegacyCore(size_t i, uint8_t* r) const;
  void EncodeExtendedCore(size_t i, uint8_t* r) const;
  void EncodeOptionalParts(size_t i, uint8_t* r) const;

  LasPointLayout layout_;
  const PointCloud& cloud_;
  std::vector<ExtraBytesSource> extra_;
  std::array<double, 3> scale_{};
  std::array<double, 3> shift_{};  // origin - offset: local + shift = global - offset
  FieldSource gps_time_, return_number_, number_of_returns_, scan_direction_, edge_,
      class_flags_, scanner_channel_, scan_angle_, user_data_, point_source_, nir_;
  std::array<FieldSource, 7> wave_;
};

}  // namespace asbuilt::io::las
