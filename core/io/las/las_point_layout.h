// Byte layouts of the LAS point data record formats 0-10, computed once per
// file so the record decoder does no per-point format dispatch.
//
//   format  size  contents (after the 20-byte core of 0-5 / 22-byte core of 6-10)
//     0      20   -
//     1      28   GPS time
//     2      26   RGB
//     3      34   GPS time, RGB
//     4      57   GPS time, wave packet (29 bytes)
//     5      63   GPS time, RGB, wave packet
//     6      30   GPS time (the 1.4 core holds it)
//     7      36   RGB
//     8      38   RGB, NIR
//     9      59   wave packet
//    10      67   RGB, NIR, wave packet
#pragma once

#include <cstdint>

namespace asbuilt::io::las {

inline constexpr int kMaxPointFormat = 10;
inline constexpr uint16_t kWavePacketBytes = 29;

// Standard record length of `format`; 0 for an unknown format.
uint16_t StandardRecordLength(int format);
// The first LAS 1.x minor version that defines `format`.
int MinimumMinorVersion(int format);
// True for formats 6-10 (the LAS 1.4 record core: 4-bit returns, 8-bit class).
inline bool IsExtendedFormat(int format) { return format >= 6; }

struct LasPointLayout {
  int format = 0;
  uint16_t standard_length = 20;
  uint16_t record_length = 20;  // >= standard_length; the rest is extra bytes
  bool extended = false;
  int gps_offset = -1;   // -1 = the format lacks the field
  int rgb_offset = -1;
  int nir_offset = -1;
  int wave_offset = -1;
};

// `record_length` 0 means the standard length.
LasPointLayout MakePointLayout(int format, uint16_t record_length = 0);

// The format that holds the given optional parts; extended selects 6-10.
// Returns -1 for a combination no format holds (legacy with NIR).
int PointFormatFor(bool extended, bool gps, bool rgb, bool nir, bool wave);

}  // namespace asbuilt::io::las
