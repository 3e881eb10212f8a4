#include "core/io/base/point_record_decoder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/io/base/endian.h"
#include "tests/support/test_support.h"

namespace asbuilt::io {
namespace {

class PointRecordDecoderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    asbuilt::testing::WriteFile(dir_.File("f.bin"), "x");
    reader_ = FileReader::Open(dir_.File("f.bin")).value();
  }
  asbuilt::testing::TempDir dir_;
  std::unique_ptr<FileReader> reader_;
};

DecodedField F(ScalarType t, PointTarget target, std::string extra = "") { return {t, target, std::move(extra)}; }

TEST_F(PointRecordDecoderTest, ConvertsEveryChannelFromInterleavedRecords) {
  // x f64 | y f32 | z i16 | rgb packed u32 | label u32 | object id f32 | intensity u16 | extra i64
  constexpr size_t kStride = 8 + 4 + 2 + 4 + 4 + 4 + 2 + 8;
  std::vector<uint8_t> rec(2 * kStride);
  auto put = [&](size_t i, size_t off, auto v) { StoreLE(rec.data() + i * kStride + off, v); };
  put(0, 0, 500000.25);  put(1, 0, 500001.5);
  put(0, 8, -1.5f);      put(1, 8, 2.0f);
  put(0, 12, int16_t{-3}); put(1, 12, int16_t{7});
  put(0, 14, uint32_t{0x00FF8001}); put(1, 14, uint32_t{0xAA000000});  // alpha byte ignored
  put(0, 18, uint32_t{0xFFFFFFFF}); put(1, 18, uint32_t{12});
  put(0, 22, 3.7f);      put(1, 22, NAN);
  put(0, 26, uint16_t{65535}); put(1, 26, uint16_t{0});
  put(0, 28, int64_t{-9000000000}); put(1, 28, int64_t{1} << 62);
  std::vector<DecodedField> fields = {
      F(ScalarType::kFloat64, PointTarget::kX),     F(ScalarType::kFloat32, PointTarget::kY),
      F(ScalarType::kInt16, PointTarget::kZ),       F(ScalarType::kUInt32, PointTarget::kPackedRgb),
      F(ScalarType::kUInt32, PointTarget::kLabel),  F(ScalarType::kFloat32, PointTarget::kObjectId),
      F(ScalarType::kUInt16, PointTarget::kIntensity), F(ScalarType::kInt64, PointTarget::kExtra, "big")};
  const size_t offsets[] = {0, 8, 12, 14, 18, 22, 26, 28};
  PointCloud cloud;
  PointRecordDecoder decoder(cloud, fields, {}, *reader_);
  std::vector<ColumnView> columns;
  for (size_t off : offsets) columns.push_back({rec.data() + off, kStride});
  ASSERT_TRUE(decoder.Decode(columns, 2, BatchLocation{}).ok());
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud.GlobalPosition(0), Eigen::Vector3d(500000.25, -1.5, -3));
  EXPECT_EQ(cloud.GlobalPosition(1), Eigen::Vector3d(500001.5, 2, 7));
  EXPECT_EQ(cloud.colors()[0], (Rgb16{65535, 128 * 257, 257}));
  EXPECT_EQ(cloud.colors()[1], (Rgb16{0, 0, 0}));
  EXPECT_EQ(cloud.labels(), (std::vector<int32_t>{-1, 12}));  // U 4 keeps the bits of -1
  EXPECT_EQ(cloud.object_ids(), (std::vector<int32_t>{3, -1}));  // float truncates, NaN = none
  EXPECT_EQ(cloud.intensity(), (std::vector<float>{65535.0f, 0.0f}));
  ASSERT_NE(cloud.FindField("big"), nullptr);
  EXPECT_EQ(cloud.FindField("big")->Get(0), -9000000000.0);
  EXPECT_EQ(decoder.ExtraNames(), std::vector<std::string>{"big"});
}

TEST_F(PointRecordDecoderTest, BigEndianColumnsAndColourScales) {
  // Field-major columns: x[2] y[2] z[2] r[2] g[2] b[2], big endian.
  std::vector<uint8_t> data(6 * 4 + 2 + 2 * 2 + 2 * 4);
  size_t o = 0;
  for (float v : {1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f}) { StoreBE(data.data() + o, v); o += 4; }
  const size_t r = o; data[o++] = 255; data[o++] = 1;                                  // uchar
  const size_t g = o; StoreBE(data.data() + o, uint16_t{1000}); StoreBE(data.data() + o + 2, uint16_t{65535}); o += 4;
  const size_t b = o; StoreBE(data.data() + o, 0.5f); StoreBE(data.data() + o + 4, 2.0f);  // float 0..1
  std::vector<DecodedField> fields = {
      F(ScalarType::kFloat32, PointTarget::kX), F(ScalarType::kFloat32, PointTarget::kY),
      F(ScalarType::kFloat32, PointTarget::kZ), F(ScalarType::kUInt8, PointTarget::kRed),
      F(ScalarType::kUInt16, PointTarget::kGreen), F(ScalarType::kFloat32, PointTarget::kBlue)};
  DecoderOptions options;
  options.big_endian = true;
  PointCloud cloud;
  PointRecordDecoder decoder(cloud, fields, options, *reader_);
  const std::vector<ColumnView> columns = {{data.data(), 4},      {data.data() + 8, 4}, {data.data() + 16, 4},
                                           {data.data() + r, 1},  {data.data() + g, 2}, {data.data() + b, 4}};
  ASSERT_TRUE(decoder.Decode(columns, 2, BatchLocation{}).ok());
  EXPECT_EQ(cloud.positions()[0], Eigen::Vector3f(1, 3, 5));
  EXPECT_EQ(cloud.positions()[1], Eigen::Vector3f(2, 4, 6));
  EXPECT_EQ(cloud.colors()[0], (Rgb16{65535, 1000, 32768}));
  EXPECT_EQ(cloud.colors()[1], (Rgb16{257, 65535, 65535}));
}

struct XyzBatch {
  std::vector<float> xyz;
  std::vector<ColumnView> Columns() const {
    const auto* p = reinterpret_cast<const uint8_t*>(xyz.data());
    return {{p, 16}, {p + 4, 16}, {p + 8, 16}, {p + 12, 16}};
  }
};

std::vector<DecodedField> XyzExtra() {
  return {F(ScalarType::kFloat32, PointTarget::kX), F(ScalarType::kFloat32, PointTarget::kY),
          F(ScalarType::kFloat32, PointTarget::kZ), F(ScalarType::kFloat32, PointTarget::kExtra, "w")};
}

TEST_F(PointRecordDecoderTest, NonFiniteErrorNamesPointAndByte) {
  XyzBatch batch{{0, 0, 0, 1, 1, INFINITY, 1, 2}};
  PointCloud cloud;
  PointRecordDecoder decoder(cloud, XyzExtra(), {}, *reader_);
  BatchLocation where;
  where.first_index = 100;
  where.first_offset = 1000;
  where.offset_stride = 16;
  auto s = decoder.Decode(batch.Columns(), 2, where);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(s.error().message.find("byte 1016"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("point 101"), std::string::npos) << s.error().message;
  EXPECT_EQ(cloud.Validate().ok(), true);  // channels stay consistent after the error
}

TEST_F(PointRecordDecoderTest, NoReturnNanDroppedEvenWithErrorPolicyButInfIsNot) {
  DecoderOptions options;
  options.nan_means_no_return = true;
  XyzBatch batch{{NAN, NAN, NAN, 7, 1, 2, 3, 8, NAN, 0, 0, 9}};
  PointCloud cloud;
  PointRecordDecoder decoder(cloud, XyzExtra(), options, *reader_);
  ASSERT_TRUE(decoder.Decode(batch.Columns(), 3, BatchLocation{}).ok());
  ASSERT_EQ(cloud.size(), 1u);
  EXPECT_EQ(decoder.dropped(), 2u);
  EXPECT_EQ(cloud.FindField("w")->Get(0), 8.0);
  XyzBatch inf{{INFINITY, 0, 0, 1}};
  EXPECT_FALSE(decoder.Decode(inf.Columns(), 1, BatchLocation{}).ok());
}

}  // namespace
}  // namespace asbuilt::io
