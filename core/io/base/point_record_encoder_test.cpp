#include "core/io/base/point_record_encoder.h"

#include <gtest/gtest.h>

#include <cstring>

#include "core/io/base/endian.h"

namespace asbuilt::io {
namespace {

PointCloud TwoPoints() {
  PointCloud cloud(Eigen::Vector3d(500000, 4000000, 0));
  cloud.AddGlobal({500000.5, 4000001.25, 10});
  cloud.AddGlobal({500002, 3999999, -1});
  cloud.colors() = {{1000, 65535, 0}, {257, 514, 771}};
  cloud.labels() = {-1, 5};
  cloud.AddField("t", ScalarType::kUInt16).Set(1, 65000);
  return cloud;
}

std::vector<EncodedField> Fields() {
  return {{"x", ScalarType::kFloat64, PointTarget::kX, 0},
          {"y", ScalarType::kFloat64, PointTarget::kY, 0},
          {"z", ScalarType::kFloat32, PointTarget::kZ, 0},
          {"rgb", ScalarType::kFloat32, PointTarget::kPackedRgb, 0},
          {"red", ScalarType::kUInt8, PointTarget::kRed, 0},
          {"label", ScalarType::kUInt32, PointTarget::kLabel, 0},
          {"t", ScalarType::kUInt16, PointTarget::kExtra, 0}};
}

TEST(PointRecordEncoder, RecordsHoldGlobalCoordinatesAndPackedColour) {
  const PointCloud cloud = TwoPoints();
  const PointRecordEncoder enc(cloud, Fields(), false);
  ASSERT_EQ(enc.record_size(), 8u + 8 + 4 + 4 + 1 + 4 + 2);
  std::vector<uint8_t> rec(2 * enc.record_size());
  enc.EncodeRecords(0, 2, rec.data());
  EXPECT_EQ(LoadLE<double>(rec.data()), 500000.5);
  EXPECT_EQ(LoadLE<double>(rec.data() + 8), 4000001.25);
  EXPECT_EQ(LoadLE<float>(rec.data() + 16), 10.0f);
  EXPECT_EQ(LoadLE<uint32_t>(rec.data() + 20), (4u << 16) | (255u << 8) | 0u);  // 1000 / 257 -> 4
  EXPECT_EQ(rec[24], 4);
  EXPECT_EQ(LoadLE<uint32_t>(rec.data() + 25), 0xFFFFFFFFu);
  const uint8_t* second = rec.data() + enc.record_size();
  EXPECT_EQ(LoadLE<uint32_t>(second + 20), 0x010203u);
  EXPECT_EQ(LoadLE<uint16_t>(second + 29), 65000);
}

TEST(PointRecordEncoder, BigEndianAndColumnsAgreeWithRecords) {
  const PointCloud cloud = TwoPoints();
  const PointRecordEncoder le(cloud, Fields(), false);
  const PointRecordEncoder be(cloud, Fields(), true);
  std::vector<uint8_t> a(2 * le.record_size()), b(2 * be.record_size());
  le.EncodeRecords(0, 2, a.data());
  be.EncodeRecords(0, 2, b.data());
  EXPECT_EQ(LoadBE<double>(b.data()), LoadLE<double>(a.data()));
  EXPECT_EQ(LoadBE<uint16_t>(b.data() + be.record_size() + 29), 65000);
  for (size_t j = 0; j < le.fields().size(); ++j) {
    const size_t size = ScalarTypeSize(le.fields()[j].type);
    std::vector<uint8_t> col(2 * size);
    le.EncodeColumn(j, 0, 2, col.data());
    for (size_t i = 0; i < 2; ++i) {
      EXPECT_EQ(0, std::memcmp(col.data() + i * size, a.data() + i * le.record_size() + le.field_offset(j), size));
    }
  }
}

TEST(PointRecordEncoder, AsciiWritesPackedColourAsItsInteger) {
  const PointCloud cloud = TwoPoints();
  const PointRecordEncoder enc(cloud, Fields(), false);
  std::string line;
  enc.AppendAscii(1, line);
  EXPECT_EQ(line, "500002 3999999 -1 66051 1 5 65000");
}

TEST(PointRecordEncoder, ColourReduction) {
  EXPECT_EQ(Color16To8(0), 0);
  EXPECT_EQ(Color16To8(65535), 255);
  EXPECT_EQ(Color16To8(128 * 257), 128);
  EXPECT_EQ(Color16To8(128), 0);
  EXPECT_EQ(Color16To8(129), 1);
  PointCloud cloud = TwoPoints();
  EXPECT_FALSE(ColorsAre8Bit(cloud));
  cloud.colors()[0] = {0, 65535, 257};
  EXPECT_TRUE(ColorsAre8Bit(cloud));
}

}  // namespace
}  // namespace asbuilt::io
