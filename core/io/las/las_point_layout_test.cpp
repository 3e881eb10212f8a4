#include "core/io/las/las_point_layout.h"

#include <gtest/gtest.h>

namespace asbuilt::io::las {
namespace {

TEST(LasPointLayout, StandardLengthsMatchTheSpecification) {
  const uint16_t expected[] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
  for (int f = 0; f <= kMaxPointFormat; ++f) {
    EXPECT_EQ(StandardRecordLength(f), expected[f]) << f;
    const LasPointLayout l = MakePointLayout(f);
    // The last part of each format ends exactly at the standard length.
    int end = l.extended ? 30 : 20;
    if (l.gps_offset >= 0) end = std::max(end, l.gps_offset + 8);
    if (l.rgb_offset >= 0) end = std::max(end, l.rgb_offset + 6);
    if (l.nir_offset >= 0) end = std::max(end, l.nir_offset + 2);
    if (l.wave_offset >= 0) end = std::max(end, l.wave_offset + int{kWavePacketBytes});
    EXPECT_EQ(end, expected[f]) << f;
  }
  EXPECT_EQ(StandardRecordLength(11), 0);
  EXPECT_EQ(StandardRecordLength(-1), 0);
}

TEST(LasPointLayout, PartsSitWhereTheSpecPutsThem) {
  EXPECT_EQ(MakePointLayout(1).gps_offset, 20);
  EXPECT_EQ(MakePointLayout(2).rgb_offset, 20);
  EXPECT_EQ(MakePointLayout(3).rgb_offset, 28);
  EXPECT_EQ(MakePointLayout(4).wave_offset, 28);
  EXPECT_EQ(MakePointLayout(5).wave_offset, 34);
  EXPECT_EQ(MakePointLayout(6).gps_offset, 22);
  EXPECT_EQ(MakePointLayout(8).nir_offset, 36);
  EXPECT_EQ(MakePointLayout(9).wave_offset, 30);
  EXPECT_EQ(MakePointLayout(10).wave_offset, 38);
  EXPECT_EQ(MakePointLayout(0).gps_offset, -1);
  EXPECT_EQ(MakePointLayout(7, 40).record_length, 40);
}

TEST(LasPointLayout, FormatForPartsAndVersions) {
  EXPECT_EQ(PointFormatFor(false, false, false, false, false), 0);
  EXPECT_EQ(PointFormatFor(false, true, false, false, false), 1);
  EXPECT_EQ(PointFormatFor(false, false, true, false, false), 2);
  EXPECT_EQ(PointFormatFor(false, true, true, false, false), 3);
  EXPECT_EQ(PointFormatFor(false, true, false, false, true), 4);
  EXPECT_EQ(PointFormatFor(false, false, true, false, true), 5);
  EXPECT_EQ(PointFormatFor(false, false, false, true, false), -1);
  EXPECT_EQ(PointFormatFor(true, false, false, false, false), 6);
  EXPECT_EQ(PointFormatFor(true, true, true, false, false), 7);
  EXPECT_EQ(PointFormatFor(true, false, false, true, false), 8);
  EXPECT_EQ(PointFormatFor(true, false, false, false, true), 9);
  EXPECT_EQ(PointFormatFor(true, false, true, false, true), 10);
  EXPECT_EQ(MinimumMinorVersion(1), 0);
  EXPECT_EQ(MinimumMinorVersion(3), 2);
  EXPECT_EQ(MinimumMinorVersion(5), 3);
  EXPECT_EQ(MinimumMinorVersion(10), 4);
}

}  // namespace
}  // namespace asbuilt::io::las
