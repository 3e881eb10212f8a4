// What WriteLas writes for a cloud: point format, LAS version, scale, offset.
//
// Point format: the cloud's content picks the smallest format that holds it.
//   - LAS 1.4 formats 6-10 when something needs them: a label > 31, a "nir"
//     or "scanner_channel" field, a return number / count > 7, the overlap
//     classification flag (bit 3), more than 2^32 - 1 points, or
//     las_minor_version = 4;
//   - then colors -> RGB, a "gps_time" field -> GPS time, wave_* fields ->
//     a waveform format, "nir" -> NIR: 0 none, 1 GPS, 2 RGB, 3 GPS+RGB,
//     4 GPS+wave, 5 GPS+RGB+wave; 6 (always GPS), 7 RGB, 8 RGB+NIR,
//     9 wave, 10 RGB+NIR+wave.
// Version: las_minor_version when given (1-4; an error when the format
// needs a later one); else 1.2 for formats 0-3, 1.3 for 4-5, 1.4 for 6-10.
// Offset: the cloud's origin, else (when the points do not fit int32 around
// it) the bounds' centre rounded to 1 m. Scale: las_scale when given, else
// the finest of 0.0001, 0.001, 0.01 m at which every coordinate fits int32.
#pragma once

#include <array>
#include <cstdint>

#include "core/cloud/point_cloud.h"
#include "core/io/base/read_options.h"

namespace asbuilt::io::las {

struct LasCloudTraits {
  uint64_t point_count = 0;
  bool has_colors = false;
  bool has_gps_time = false;
  bool has_nir = false;
  bool has_wave = false;
  bool has_scanner_channel = false;
  bool has_overlap_flag = false;
  int32_t min_label = 0;  // over labelled points; 0 when the cloud has no labels
  int32_t max_label = 0;
  int max_return = 0;     // largest return number or number of returns
};

LasCloudTraits InspectCloud(const PointCloud& cloud);

struct LasFormatChoice {
  int point_format = 0;
  int minor_version = 2;
};
// kInvalidArgument for labels outside -1..255, a bad las_minor_version or a
// version that cannot hold the cloud.
Result<LasFormatChoice> ChoosePointFormat(const LasCloudTraits& traits, int forced_minor);

struct LasWritePlan {
  int point_format = 0;
  int minor_version = 2;
  std::array<double, 3> scale{0.001, 0.001, 0.001};
  std::array<double, 3> offset{0, 0, 0};
};

// Offset and scale for points within `bounds` (global), see above.
Result<LasWritePlan> ChooseScaleAndOffset(const Bounds3d& bounds, const Eigen::Vector3d& origin,
                                          double requested_scale, LasWritePlan plan);

Result<LasWritePlan> PlanLasWrite(const PointCloud& cloud, const WriteOptions& options);

}  // namespace asbuilt::io::las
