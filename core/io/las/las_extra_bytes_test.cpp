#include "core/io/las/las_extra_bytes.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace asbuilt::io::las {
namespace {

using ::testing::HasSubstr;

TEST(LasExtraBytes, DataTypesMapBothWays) {
  for (uint8_t t = 1; t <= 10; ++t) {
    const auto type = ScalarTypeFromLas(t);
    ASSERT_TRUE(type.has_value());
    EXPECT_EQ(LasDataTypeFrom(*type), t);
  }
  EXPECT_EQ(ScalarTypeFromLas(1), ScalarType::kUInt8);
  EXPECT_EQ(ScalarTypeFromLas(2), ScalarType::kInt8);
  EXPECT_EQ(ScalarTypeFromLas(10), ScalarType::kFloat64);
  EXPECT_FALSE(ScalarTypeFromLas(0).has_value());
  EXPECT_FALSE(ScalarTypeFromLas(11).has_value());
}

TEST(LasExtraBytes, DescriptorsRoundTrip) {
  std::vector<ExtraBytesDescriptor> in(2);
  in[0].data_type = 9;
  in[0].name = "reflectance";
  in[0].description = "dB";
  in[1].data_type = 3;
  in[1].options = 1 << 3;
  in[1].name = std::string(32, 'n');
  in[1].scale = {0.5, 1, 1};
  const auto payload = SerializeExtraBytesVlr(in);
  ASSERT_EQ(payload.size(), 2 * kExtraBytesDescriptorSize);
  EXPECT_EQ(payload[2], 9);  // data type at byte 2, name at byte 4
  EXPECT_EQ(payload[4], 'r');
  std::vector<std::string> w;
  const auto out = ParseExtraBytesVlr(payload, w);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].name, "reflectance");
  EXPECT_EQ(out[0].description, "dB");
  EXPECT_EQ(out[1].name, std::string(32, 'n'));
  EXPECT_EQ(out[1].scale[0], 0.5);
  EXPECT_TRUE(w.empty());
}

TEST(LasExtraBytes, LayoutPlacesScalarsArraysAndSkipsUndocumentedBytes) {
  std::vector<ExtraBytesDescriptor> d(4);
  d[0].data_type = 4;  // int16
  d[0].name = "a";
  d[1].data_type = 0;  // 3 undocumented bytes
  d[1].options = 3;
  d[2].data_type = 29;  // float[3]
  d[2].name = "v";
  d[3].data_type = 1;
  d[3].options = 1 << 4;
  d[3].offset[0] = 100;
  d[3].name = "o";
  std::vector<std::string> w;
  const auto cols = LayoutExtraBytes(d, 20, 20 + 2 + 3 + 12 + 1 + 2, w);
  ASSERT_EQ(cols.size(), 5u);
  EXPECT_EQ(cols[0].name, "a");
  EXPECT_EQ(cols[0].record_offset, 20);
  EXPECT_EQ(cols[1].name, "v_0");
  EXPECT_EQ(cols[1].record_offset, 25);
  EXPECT_EQ(cols[1].stored_type, ScalarType::kFloat32);
  EXPECT_EQ(cols[3].name, "v_2");
  EXPECT_EQ(cols[3].record_offset, 33);
  EXPECT_EQ(cols[4].record_offset, 37);
  EXPECT_TRUE(cols[4].scaled);
  EXPECT_EQ(cols[4].offset, 100);
  EXPECT_EQ(cols[4].field_type(), ScalarType::kFloat64);
  ASSERT_EQ(w.size(), 2u);  // undocumented bytes, 2 bytes not described
  EXPECT_THAT(w[0], HasSubstr("undocumented"));
  EXPECT_THAT(w[1], HasSubstr("2 bytes per record"));
}

TEST(LasExtraBytes, DescriptorsBeyondTheRecordAreDropped) {
  std::vector<ExtraBytesDescriptor> d(2);
  d[0].data_type = 10;
  d[0].name = "fits";
  d[1].data_type = 10;
  d[1].name = "beyond";
  std::vector<std::string> w;
  const auto cols = LayoutExtraBytes(d, 20, 32, w);
  ASSERT_EQ(cols.size(), 1u);
  EXPECT_EQ(cols[0].name, "fits");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_THAT(w[0], HasSubstr("beyond"));
  w.clear();
  d[0].data_type = 99;
  EXPECT_TRUE(LayoutExtraBytes(d, 20, 40, w).empty());
  EXPECT_THAT(w[0], HasSubstr("unknown data type 99"));
}

}  // namespace
}  // namespace asbuilt::io::las
