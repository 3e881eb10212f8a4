// ReadLas on hand-built files (spec byte layouts) and broken files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/io/las/las_format.h"
#include "core/io/las/las_test_bytes.h"
#include "tests/support/test_support.h"

namespace asbuilt::io {
namespace {

using asbuilt::testing::TempDir;
using asbuilt::testing::WriteFile;
using las::testing::Append;
using las::testing::HandHeader;
using las::testing::PutAt;
using las::testing::Vlr;
using ::testing::HasSubstr;

// One format-3 record (LAS 1.2) with every field set to a known value.
std::string Format3Record(int32_t x, int32_t y, int32_t z) {
  std::string r;
  Append<int32_t>(r, x);
  Append<int32_t>(r, y);
  Append<int32_t>(r, z);
  Append<uint16_t>(r, 4321);                   // intensity
  Append<uint8_t>(r, 2 | (3 << 3) | (1 << 6)); // return 2 of 3, scan direction 1, edge 0
  Append<uint8_t>(r, 6 | (1 << 5) | (1 << 7)); // class 6 (building), synthetic + withheld
  Append<int8_t>(r, -12);                      // scan angle rank
  Append<uint8_t>(r, 200);                     // user data
  Append<uint16_t>(r, 31000);                  // point source id
  Append<double>(r, 123456.789);               // gps time
  Append<uint16_t>(r, 65535);
  Append<uint16_t>(r, 256);
  Append<uint16_t>(r, 1);
  return r;
}

HandHeader Utm3(uint64_t count) {
  HandHeader h;
  h.minor = 2;
  h.format = 3;
  h.record_length = 34;
  h.count = count;
  h.scale[0] = h.scale[1] = h.scale[2] = 0.001;
  h.offset[0] = 500000;
  h.offset[1] = 4000000;
  h.min[0] = 500000;
  h.max[0] = 500002;
  h.min[1] = 4000000;
  h.max[1] = 4000002;
  h.min[2] = 0;
  h.max[2] = 2;
  return h;
}

Result<ReadResult> ReadBytes(const TempDir& dir, const std::string& bytes,
                             const std::string& name = "hand.las") {
  const std::string path = dir.File(name);
  WriteFile(path, bytes);
  return ReadLas(path);
}

void ExpectError(const Result<ReadResult>& r, ErrorCode code, const std::string& needle) {
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, code) << r.error().message;
  EXPECT_THAT(r.error().message, HasSubstr("hand.las"));
  EXPECT_THAT(r.error().message, HasSubstr("byte"));
  EXPECT_THAT(r.error().message, HasSubstr(needle));
}

TEST(LasReader, DecodesAHandBuiltFormat3FileFieldByField) {
  TempDir dir;
  const std::string file =
      Utm3(2).Bytes() + Format3Record(1234, 1000, 1500) + Format3Record(2000, 2000, 2000);
  auto r = ReadBytes(dir, file);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const PointCloud& c = r->cloud;
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(r->report.format, "las 1.2 point format 3");
  EXPECT_NEAR(c.GlobalPosition(0).x(), 500001.234, 1e-6);
  EXPECT_NEAR(c.GlobalPosition(0).y(), 4000001.000, 1e-6);
  EXPECT_NEAR(c.GlobalPosition(0).z(), 1.5, 1e-6);
  EXPECT_EQ(c.intensity()[0], 4321.0f);
  EXPECT_EQ(c.labels()[0], 6);
  EXPECT_EQ(c.colors()[0], (Rgb16{65535, 256, 1}));
  EXPECT_EQ(c.FindField("return_number")->Get(0), 2);
  EXPECT_EQ(c.FindField("number_of_returns")->Get(0), 3);
  EXPECT_EQ(c.FindField("scan_direction_flag")->Get(0), 1);
  EXPECT_EQ(c.FindField("edge_of_flight_line")->Get(0), 0);
  EXPECT_EQ(c.FindField("classification_flags")->Get(0), 1 | 4);  // synthetic, withheld
  EXPECT_EQ(c.FindField("scan_angle")->Get(0), -12);
  EXPECT_EQ(c.FindField("user_data")->Get(0), 200);
  EXPECT_EQ(c.FindField("point_source_id")->Get(0), 31000);
  EXPECT_EQ(c.FindField("gps_time")->Get(0), 123456.789);
  EXPECT_EQ(c.FindField("gps_time")->type(), ScalarType::kFloat64);
  EXPECT_TRUE(r->report.warnings.empty());
}

TEST(LasReader, DecodesAHandBuiltFormat6RecordOfLas14) {
  TempDir dir;
  HandHeader h;
  h.minor = 4;
  h.format = 6;
  h.record_length = 30;
  h.count = 1;
  h.max[0] = h.max[1] = h.max[2] = 10;
  std::string r;
  Append<int32_t>(r, 100);
  Append<int32_t>(r, 200);
  Append<int32_t>(r, 300);
  Append<uint16_t>(r, 7);
  Append<uint8_t>(r, 9 | (12 << 4));                       // return 9 of 12
  Append<uint8_t>(r, 0x8 | (2 << 4) | (1 << 7));           // overlap, channel 2, edge
  Append<uint8_t>(r, 200);                                 // class 200
  Append<uint8_t>(r, 5);                                   // user data
  Append<int16_t>(r, -15000);                              // -90 degrees
  Append<uint16_t>(r, 4);
  Append<double>(r, 1.5e9);
  auto read = ReadBytes(dir, h.Bytes() + r);
  ASSERT_TRUE(read.ok()) << read.error().message;
  const PointCloud& c = read->cloud;
  EXPECT_NEAR(c.GlobalPosition(0).z(), 3.0, 1e-6);
  EXPECT_EQ(c.labels()[0], 200);
  EXPECT_EQ(c.FindField("return_number")->Get(0), 9);
  EXPECT_EQ(c.FindField("number_of_returns")->Get(0), 12);
  EXPECT_EQ(c.FindField("classification_flags")->Get(0), 8);
  EXPECT_EQ(c.FindField("scanner_channel")->Get(0), 2);
  EXPECT_EQ(c.FindField("edge_of_flight_line")->Get(0), 1);
  EXPECT_EQ(c.FindField("scan_direction_flag")->Get(0), 0);
  EXPECT_NEAR(c.FindField("scan_angle")->Get(0), -90.0, 1e-4);
  EXPECT_EQ(c.FindField("gps_time")->Get(0), 1.5e9);
  EXPECT_FALSE(c.has_colors());
}

TEST(LasReader, ExtraBytesDescribedByTheVlrBecomeFields) {
  TempDir dir;
  HandHeader h = Utm3(1);
  h.record_length = 34 + 2 + 4 + 1;  // uint16 scaled, float, undocumented byte
  std::string payload(3 * 192, '\0');
  payload[2] = 3;  // uint16
  payload[3] = 1 << 3 | 1 << 4;
  std::memcpy(payload.data() + 4, "temperature", 11);
  PutAt<double>(payload, 112, 0.01);
  PutAt<double>(payload, 136, -40.0);
  payload[192 + 2] = 9;  // float
  std::memcpy(payload.data() + 192 + 4, "range", 5);
  payload[384 + 2] = 0;  // undocumented, 1 byte
  payload[384 + 3] = 1;
  const std::string vlr = Vlr("LASF_Spec", 4, payload);
  h.vlr_count = 1;
  h.vlr_bytes = static_cast<uint32_t>(vlr.size());
  std::string record = Format3Record(0, 0, 0);
  Append<uint16_t>(record, 6500);  // 65.00 - 40 = 25.00 degrees
  Append<float>(record, 12.5f);
  Append<uint8_t>(record, 0xEE);
  auto r = ReadBytes(dir, h.Bytes() + vlr + record);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const ScalarField* t = r->cloud.FindField("temperature");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->type(), ScalarType::kFloat64);
  EXPECT_NEAR(t->Get(0), 25.0, 1e-12);
  const ScalarField* range = r->cloud.FindField("range");
  ASSERT_NE(range, nullptr);
  EXPECT_EQ(range->type(), ScalarType::kFloat32);
  EXPECT_EQ(range->Get(0), 12.5);
  EXPECT_THAT(r->report.warnings, ::testing::Contains(HasSubstr("undocumented")));
}

TEST(LasReader, UndescribedExtraBytesAreSkippedWithAWarning) {
  TempDir dir;
  HandHeader h = Utm3(2);
  h.record_length = 40;
  const std::string pad(6, '\x55');
  auto r = ReadBytes(dir, h.Bytes() + Format3Record(1, 2, 3) + pad + Format3Record(4, 5, 6) + pad);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_NEAR(r->cloud.GlobalPosition(1).x(), 500000.004, 1e-6);
  EXPECT_EQ(r->cloud.colors()[1], (Rgb16{65535, 256, 1}));
  ASSERT_EQ(r->report.warnings.size(), 1u);
  EXPECT_THAT(r->report.warnings[0], HasSubstr("6 extra bytes"));
}

TEST(LasReader, GeoKeysAndWktVlrsGiveTheFrame) {
  TempDir dir;
  std::string keys;
  for (uint16_t v : {1, 1, 0, 3, 1024, 0, 1, 1, 3072, 0, 1, 26915, 3076, 0, 1, 9002}) {
    Append<uint16_t>(keys, v);
  }
  const std::string vlr = Vlr("LASF_Projection", 34735, keys);
  HandHeader h = Utm3(1);
  h.vlr_count = 1;
  h.vlr_bytes = static_cast<uint32_t>(vlr.size());
  auto r = ReadBytes(dir, h.Bytes() + vlr + Format3Record(0, 0, 0));
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.coordinate_system().crs, "EPSG:26915");
  EXPECT_EQ(r->cloud.coordinate_system().unit, LengthUnit::kFoot);
}

TEST(LasReader, WktInAnEvlrIsFound) {
  TempDir dir;
  HandHeader h;
  h.minor = 4;
  h.format = 6;
  h.record_length = 30;
  h.count = 1;
  h.global_encoding = 1 << 4;
  h.max[0] = h.max[1] = h.max[2] = 1;
  std::string file = h.Bytes() + std::string(30, '\0');
  const std::string wkt = "PROJCS[\"WGS 84 / UTM zone 33N\",UNIT[\"metre\",1]]";
  PutAt<uint64_t>(file, 235, file.size());
  PutAt<uint32_t>(file, 243, 1);
  std::string evlr(60, '\0');
  std::memcpy(evlr.data() + 2, "LASF_Projection", 15);
  PutAt<uint16_t>(evlr, 18, 2112);
  PutAt<uint64_t>(evlr, 20, wkt.size() + 1);
  file += evlr + wkt + std::string(1, '\0');
  auto r = ReadBytes(dir, file);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.coordinate_system().crs, wkt);
  EXPECT_EQ(r->cloud.coordinate_system().unit, LengthUnit::kMetre);
}

TEST(LasReader, WrongHeaderBoundsDoNotBreakUtmCoordinates) {
  TempDir dir;
  HandHeader h = Utm3(2);
  for (int a = 0; a < 3; ++a) h.min[a] = h.max[a] = 0;  // a careless writer
  auto r = ReadBytes(dir, h.Bytes() + Format3Record(1, 2, 3) + Format3Record(100000, 5, 6));
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_NEAR(r->cloud.GlobalPosition(1).x(), 500100.0, 5e-4);
  EXPECT_THAT(r->report.warnings, ::testing::Contains(HasSubstr("header bounds")));
}

TEST(LasReader, LazIsRefusedByFormatBitAndByVlr) {
  TempDir dir;
  std::string by_bit = Utm3(1).Bytes() + Format3Record(0, 0, 0);
  by_bit[104] = static_cast<char>(3 | 0x80);
  auto r = ReadBytes(dir, by_bit, "f.laz");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kUnsupportedFormat);
  EXPECT_EQ(r.error().message,
            dir.File("f.laz") +
                ": LAZ (LASzip-compressed LAS) is not supported yet; decompress it to .las first "
                "(e.g. `laszip -i f.laz -o f.las` or PDAL)");
  EXPECT_TRUE(IsLazHeader(reinterpret_cast<const uint8_t*>(by_bit.data()), 227));

  const std::string vlr = Vlr("laszip encoded", 22204, std::string(34, '\0'));
  HandHeader h = Utm3(1);
  h.vlr_count = 1;
  h.vlr_bytes = static_cast<uint32_t>(vlr.size());
  const std::string by_vlr = h.Bytes() + vlr + Format3Record(0, 0, 0);
  r = ReadBytes(dir, by_vlr, "g.laz");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kUnsupportedFormat);
  EXPECT_THAT(r.error().message, HasSubstr("LAZ (LASzip-compressed LAS) is not supported yet"));
  const auto* bytes = reinterpret_cast<const uint8_t*>(by_vlr.data());
  EXPECT_TRUE(IsLazHeader(bytes, by_vlr.size()));
  EXPECT_FALSE(IsLazHeader(bytes, 227));  // the VLR is not in the bytes handed over
  const std::string plain = Utm3(1).Bytes();
  EXPECT_FALSE(IsLazHeader(reinterpret_cast<const uint8_t*>(plain.data()), plain.size()));
  EXPECT_FALSE(IsLazHeader(reinterpret_cast<const uint8_t*>("PLY"), 3));
}

TEST(LasReader, TruncatedPointDataNamesTheByte) {
  TempDir dir;
  std::string file = Utm3(3).Bytes() + Format3Record(0, 0, 0) + Format3Record(0, 0, 0) +
                     Format3Record(0, 0, 0);
  file.resize(file.size() - 10);
  ExpectError(ReadBytes(dir, file), ErrorCode::kInvalidData, "declares 3 points");
}

TEST(LasReader, VlrsThatOverrunThePointDataAreAnError) {
  TempDir dir;
  HandHeader h = Utm3(1);
  h.vlr_count = 1;
  h.vlr_bytes = 54;
  std::string vlr = Vlr("LASF_Projection", 34735, "");
  PutAt<uint16_t>(vlr, 20, 500);  // payload claims 500 bytes
  ExpectError(ReadBytes(dir, h.Bytes() + vlr + Format3Record(0, 0, 0)), ErrorCode::kInvalidData,
              "runs past the start of point data");
  HandHeader many = Utm3(1);
  many.vlr_count = 1000000;  // a count that lies
  ExpectError(ReadBytes(dir, many.Bytes() + Format3Record(0, 0, 0)), ErrorCode::kInvalidData,
              "VLR count lies");
}

TEST(LasReader, PointsTooFarApartForFloatOffsetsAreAnError) {
  TempDir dir;
  HandHeader h = Utm3(2);
  h.max[0] = 530000;
  auto r = ReadBytes(dir, h.Bytes() + Format3Record(0, 0, 0) + Format3Record(2000000000, 0, 0));
  ExpectError(r, ErrorCode::kInvalidData, "16 km");
}

TEST(LasReader, MissingFileIsNotFound) {
  auto r = ReadLas("/nonexistent/dir/x.las");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kNotFound);
  EXPECT_THAT(r.error().message, HasSubstr("x.las"));
}

TEST(LasReader, CancellationStopsTheRead) {
  TempDir dir;
  const std::string path = dir.File("c.las");
  WriteFile(path, Utm3(1).Bytes() + Format3Record(0, 0, 0));
  ReadOptions options;
  options.progress = Progress([](std::string_view, double) { return false; });
  auto r = ReadLas(path, options);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kCancelled);
}

}  // namespace
}  // namespace asbuilt::io
