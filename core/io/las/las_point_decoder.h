// Decodes LAS point records into a PointCloud's channels and fields.
//
// Set up once per file: the constructor adds every channel and field the
// layout holds, sized for the whole file, and keeps raw destination
// pointers, so decoding a batch is a tight loop without allocations or
// per-point format dispatch. Positions are not stored here: Position() gives
// the global coordinate (X * scale + offset in double) for the caller's
// LocalFrameBuilder.
#pragma once

#include <Eigen/Core>
#include <array>
#include <span>
#include <string>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/io/las/las_extra_bytes.h"
#include "core/io/las/las_fields.h"
#include "core/io/las/las_point_layout.h"
#include "core/io/las/las_scalar_io.h"

namespace asbuilt::io::las {

class LasPointDecoder {
 public:
  // `kept_fields` receives the names of the extra fields created.
  LasPointDecoder(const LasPointLayout& layout, std::span<const ExtraBytesColumn> extra,
                  const std::array<double, 3>& scale, const std::array<double, 3>& offset,
                  PointCloud& cloud, size_t point_count, std::vector<std::string>& kept_fields,
                  std::vector<std::string>& warnings);

  Eigen::Vector3d Position(const uint8_t* record) const {
    return {LoadLE<int32_t>(record) * scale_[0] + offset_[0],
            LoadLE<int32_t>(record + 4) * scale_[1] + offset_[1],
            LoadLE<int32_t>(record + 8) * scale_[2] + offset_[2]};
  }

  // Decodes everything but the position of `n` consecutive records (record
  // length apart) into points first .. first + n - 1.
  void DecodeAttributes(const uint8_t* records, size_t first, size_t n) const;

 private:
  struct ExtraSink {
    ExtraBytesColumn column;
    StridedValues dst;
    bool raw_copy = false;  // same type, unscaled: copy the bytes
  };
  uint8_t* AddField(PointCloud& cloud, const LasFieldSpec& spec, size_t n,
                    std::vector<std::string>& kept);
  void SetUpExtraBytes(std::span<const ExtraBytesColumn> extra, PointCloud& cloud, size_t n,
                       std::vector<std::string>& kept, std::vector<std::string>& warnings);
  void DecodeLegacyCore(const uint8_t* r, size_t i) const;
  void DecodeExtendedCore(const uint8_t* r, size_t i) const;
  void DecodeOptionalParts(const uint8_t* r, size_t i) const;
  void DecodeExtra(const uint8_t* r, size_t i) const;

  LasPointLayout layout_;
  std::array<double, 3> scale_{};
  std::array<double, 3> offset_{};
  float* intensity_ = nullptr;
  int32_t* labels_ = nullptr;
  Rgb16* colors_ = nullptr;
  uint8_t* return_number_ = nullptr;
  uint8_t* number_of_returns_ = nullptr;
  uint8_t* scan_direction_ = nullptr;
  uint8_t* edge_ = nullptr;
  uint8_t* class_flags_ = nullptr;
  uint8_t* scanner_channel_ = nullptr;
  uint8_t* scan_angle_ = nullptr;   // float32
  uint8_t* user_data_ = nullptr;
  uint8_t* point_source_ = nullptr;  // uint16
  uint8_t* gps_time_ = nullptr;      // float64
  uint8_t* nir_ = nullptr;           // uint16
  std::array<uint8_t*, 7> wave_{};   // kWaveFields order
  std::vector<ExtraSink> extra_;
};

}  // namespace asbuilt::io::las
