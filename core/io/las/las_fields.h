// Names and types of the extra ScalarFields the LAS reader creates for the
// record fields the PointCloud has no channel for. The writer recognises
// the same names, so a LAS -> LAS round trip keeps every field.
//
// scan_angle is float32 degrees in both generations of the record: the
// legacy "scan angle rank" is whole degrees, the LAS 1.4 field counts
// 0.006 degree steps; the writer converts back with rounding, which is exact
// for values that came from a LAS file.
// classification_flags uses the LAS 1.4 bit order in every format: bit 0
// synthetic, 1 key-point, 2 withheld, 3 overlap (formats 0-5 hold bits 0-2
// in the top 3 bits of the classification byte).
#pragma once

#include <string_view>

#include "core/cloud/scalar_field.h"

namespace asbuilt::io::las {

struct LasFieldSpec {
  std::string_view name;
  ScalarType type;
};

inline constexpr LasFieldSpec kGpsTime{"gps_time", ScalarType::kFloat64};
inline constexpr LasFieldSpec kReturnNumber{"return_number", ScalarType::kUInt8};
inline constexpr LasFieldSpec kNumberOfReturns{"number_of_returns", ScalarType::kUInt8};
inline constexpr LasFieldSpec kScanDirectionFlag{"scan_direction_flag", ScalarType::kUInt8};
inline constexpr LasFieldSpec kEdgeOfFlightLine{"edge_of_flight_line", ScalarType::kUInt8};
inline constexpr LasFieldSpec kClassificationFlags{"classification_flags", ScalarType::kUInt8};
inline constexpr LasFieldSpec kScannerChannel{"scanner_channel", ScalarType::kUInt8};
inline constexpr LasFieldSpec kScanAngle{"scan_angle", ScalarType::kFloat32};
inline constexpr LasFieldSpec kUserData{"user_data", ScalarType::kUInt8};
inline constexpr LasFieldSpec kPointSourceId{"point_source_id", ScalarType::kUInt16};
inline constexpr LasFieldSpec kNir{"nir", ScalarType::kUInt16};
inline constexpr LasFieldSpec kWavePacketIndex{"wave_packet_index", ScalarType::kUInt8};
inline constexpr LasFieldSpec kWavePacketOffset{"wave_packet_offset", ScalarType::kUInt64};
inline constexpr LasFieldSpec kWavePacketSize{"wave_packet_size", ScalarType::kUInt32};
inline constexpr LasFieldSpec kWaveReturnLocation{"wave_return_location", ScalarType::kFloat32};
inline constexpr LasFieldSpec kWaveXt{"wave_x_t", ScalarType::kFloat32};
inline constexpr LasFieldSpec kWaveYt{"wave_y_t", ScalarType::kFloat32};
inline constexpr LasFieldSpec kWaveZt{"wave_z_t", ScalarType::kFloat32};

// Every field above, in record order.
inline constexpr LasFieldSpec kAllRecordFields[] = {
    kGpsTime,         kReturnNumber,  kNumberOfReturns, kScanDirectionFlag, kEdgeOfFlightLine,
    kClassificationFlags, kScannerChannel, kScanAngle,  kUserData,          kPointSourceId,
    kNir,             kWavePacketIndex, kWavePacketOffset, kWavePacketSize, kWaveReturnLocation,
    kWaveXt,          kWaveYt,        kWaveZt};

inline constexpr LasFieldSpec kWaveFields[] = {kWavePacketIndex,    kWavePacketOffset,
                                               kWavePacketSize,     kWaveReturnLocation,
                                               kWaveXt,             kWaveYt,
                                               kWaveZt};

// Channels without a LAS field travel as extra bytes under these names and
// come back as channels.
inline constexpr std::string_view kNormalNames[] = {"nx", "ny", "nz"};
inline constexpr std::string_view kCurvatureName = "curvature";
inline constexpr std::string_view kObjectIdName = "object_id";

// True for a name above (a record field the writer encodes itself).
bool IsLasRecordField(std::string_view name);

}  // namespace asbuilt::io::las
