#include "core/io/las/las_point_layout.h"

namespace asbuilt::io::las {

uint16_t StandardRecordLength(int format) {
  static constexpr uint16_t kLengths[] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
  if (format < 0 || format > kMaxPointFormat) return 0;
  return kLengths[format];
}

int MinimumMinorVersion(int format) {
  if (format <= 1) return 0;
  if (format <= 3) return 2;
  if (format <= 5) return 3;
  return 4;
}

LasPointLayout MakePointLayout(int format, uint16_t record_length) {
  LasPointLayout l;
  l.format = format;
  l.standard_length = StandardRecordLength(format);
  l.record_length = record_length == 0 ? l.standard_length : record_length;
  l.extended = IsExtendedFormat(format);
  switch (format) {
    case 0: break;
    case 1: l.gps_offset = 20; break;
    case 2: l.rgb_offset = 20; break;
    case 3: l.gps_offset = 20; l.rgb_offset = 28; break;
    case 4: l.gps_offset = 20; l.wave_offset = 28; break;
    case 5: l.gps_offset = 20; l.rgb_offset = 28; l.wave_offset = 34; break;
    case 6: l.gps_offset = 22; break;
    case 7: l.gps_offset = 22; l.rgb_offset = 30; break;
    case 8: l.gps_offset = 22; l.rgb_offset = 30; l.nir_offset = 36; break;
    case 9: l.gps_offset = 22; l.wave_offset = 30; break;
    case 10:
      l.gps_offset = 22; l.rgb_offset = 30; l.nir_offset = 36; l.wave_offset = 38;
      break;
    default: break;
  }
  return l;
}

int PointFormatFor(bool extended, bool gps, bool rgb, bool nir, bool wave) {
  if (extended) {
    if (wave) return (rgb || nir) ? 10 : 9;
    if (nir) return 8;
    return rgb ? 7 : 6;
  }
  if (nir) return -1;
  if (wave) return rgb ? 5 : 4;
  if (rgb) return gps ? 3 : 2;
  return gps ? 1 : 0;
}

}  // namespace asbuilt::io::las
