// The metadata a drone writes into its photos, as JPEG APP1 payloads:
//
// * EXIF (CIPA DC-008 / TIFF 6): IFD0 with Make, Model, Orientation,
//   DateTime and the pointers; the Exif IFD with ExifVersion,
//   DateTimeOriginal, FocalLength, FocalLengthIn35mmFilm, FocalPlaneX/Y-
//   Resolution (pixels per centimetre, unit 3), PixelX/YDimension; and,
//   when given, the GPS IFD with GPSVersionID 2.3.0.0, GPSLatitudeRef/
//   GPSLatitude, GPSLongitudeRef/GPSLongitude, GPSAltitudeRef/GPSAltitude,
//   GPSMapDatum "WGS-84". Little-endian ("II").
// * XMP with DJI's drone-dji namespace: AbsoluteAltitude, RelativeAltitude,
//   GimbalYaw/Pitch/RollDegree, FlightYaw/Pitch/RollDegree.
//
// Angles are degrees, minutes and seconds as rationals d/1, m/1, s/10^7:
// 1e-7 arcsecond (3 um on the ground) so RTK centimetres survive with room
// to spare; the altitude is metres / 10^4 (0.1 mm).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/common/error.h"

namespace asbuilt::synth {

struct ExifGps {
  double latitude_deg = 0.0;   // south negative, |lat| <= 90
  double longitude_deg = 0.0;  // west negative, |lon| <= 180
  double altitude_m = 0.0;     // negative: below the reference (GPSAltitudeRef 1)
};

struct ExifTags {
  std::string make, model;       // ASCII
  std::string date_time;         // "YYYY:MM:DD HH:MM:SS"
  double focal_length_mm = 0.0;  // > 0
  int focal_length_35mm = 0;     // > 0, rounded; 0 leaves the tag out
  double focal_plane_px_per_cm = 0.0;  // > 0: pixels per centimetre of sensor, both axes
  uint32_t width = 0, height = 0;      // px
  std::optional<ExifGps> gps;
};

struct DjiXmp {
  double absolute_altitude_m = 0.0;
  double relative_altitude_m = 0.0;  // above the take-off point
  double gimbal_yaw_deg = 0.0, gimbal_pitch_deg = 0.0, gimbal_roll_deg = 0.0;
  double flight_yaw_deg = 0.0, flight_pitch_deg = 0.0, flight_roll_deg = 0.0;
};

// A rational d/1, m/1, s/10^7 triple for |degrees|; carries when the
// seconds round up to 60.
std::array<std::array<uint32_t, 2>, 3> DegreesToDmsRationals(double degrees);

// "Exif\0\0" + the TIFF structure: the APP1 payload (without the marker
// and length). kInvalidArgument for a value the tags cannot hold (non-ASCII
// text, a date not 19 characters, GPS out of range, non-positive focal
// length), or a block over the 65533 bytes an APP1 segment allows.
Result<std::vector<uint8_t>> BuildExifApp1(const ExifTags& tags);

// "http://ns.adobe.com/xap/1.0/\0" + an XMP packet: the APP1 payload.
std::vector<uint8_t> BuildDjiXmpApp1(const DjiXmp& xmp);

}  // namespace asbuilt::synth
