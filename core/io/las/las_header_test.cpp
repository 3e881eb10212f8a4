#include "core/io/las/las_header.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/io/base/endian.h"
#include "core/io/las/las_test_bytes.h"

namespace asbuilt::io::las {
namespace {

using ::testing::HasSubstr;
using testing::HandHeader;

std::span<const uint8_t> Span(const std::string& s) {
  return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

// A header plus `count` zero records, so the size checks pass.
std::string FileWith(const HandHeader& h) {
  return h.Bytes() + std::string(h.count * h.record_length, '\0');
}

Result<LasHeader> Parse(const std::string& file, std::vector<std::string>* warnings = nullptr) {
  std::vector<std::string> w;
  auto r = ParseLasHeader(Span(file), file.size(), "scan.las", warnings ? *warnings : w);
  return r;
}

void ExpectError(const Result<LasHeader>& r, ErrorCode code, const std::string& needle) {
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, code) << r.error().message;
  EXPECT_THAT(r.error().message, HasSubstr("scan.las"));
  EXPECT_THAT(r.error().message, HasSubstr("byte"));
  EXPECT_THAT(r.error().message, HasSubstr(needle));
}

TEST(LasHeader, ReadsSpecOffsetsOfAHandBuiltHeader) {
  HandHeader h;
  h.minor = 2;
  h.format = 3;
  h.record_length = 34;
  h.count = 3;
  h.scale[0] = 0.001;
  h.offset[1] = 4000000.0;
  h.min[0] = -1.5;
  h.max[2] = 99.25;
  auto r = Parse(FileWith(h));
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->version_minor, 2);
  EXPECT_EQ(r->point_format(), 3);
  EXPECT_EQ(r->record_length, 34);
  EXPECT_EQ(r->point_count(), 3u);
  EXPECT_EQ(r->header_size, 227);
  EXPECT_EQ(r->offset_to_point_data, 227u);
  EXPECT_EQ(r->scale[0], 0.001);
  EXPECT_EQ(r->offset[1], 4000000.0);
  EXPECT_EQ(r->min[0], -1.5);
  EXPECT_EQ(r->max[2], 99.25);
  EXPECT_EQ(r->system_identifier, "hand-built");
}

TEST(LasHeader, SerializeParseRoundTripEveryVersion) {
  for (int minor : {0, 1, 2, 3, 4}) {
    LasHeader h;
    h.version_minor = static_cast<uint8_t>(minor);
    h.header_size = static_cast<uint16_t>(StandardHeaderSize(minor));
    h.offset_to_point_data = h.header_size;
    h.point_format_byte = minor >= 4 ? 6 : 1;
    h.record_length = minor >= 4 ? 30 : 28;
    h.file_source_id = 77;
    h.global_encoding = 1;
    h.system_identifier = "sys";
    h.generating_software = "gen";
    h.creation_day = 200;
    h.creation_year = 2024;
    h.scale = {0.01, 0.001, 0.0001};
    h.offset = {500000, 4000000, -10};
    h.min = {1, 2, 3};
    h.max = {4, 5, 6};
    h.legacy_point_count = minor >= 4 ? 0 : 2;
    h.legacy_points_by_return = {2, 0, 0, 0, 0};
    h.waveform_data_start = minor >= 3 ? 1234 : 0;
    h.point_count_64 = minor >= 4 ? 2 : 0;
    h.points_by_return_64[0] = minor >= 4 ? 2 : 0;
    h.points_by_return_64[14] = minor >= 4 ? 9 : 0;
    std::vector<uint8_t> bytes = SerializeLasHeader(h);
    ASSERT_EQ(bytes.size(), StandardHeaderSize(minor));
    bytes.resize(bytes.size() + 2 * h.record_length, 0);
    std::vector<std::string> w;
    auto r = ParseLasHeader(bytes, bytes.size(), "x.las", w);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->file_source_id, 77);
    EXPECT_EQ(r->global_encoding, 1);
    EXPECT_EQ(r->generating_software, "gen");
    EXPECT_EQ(r->creation_day, 200);
    EXPECT_EQ(r->creation_year, 2024);
    EXPECT_EQ(r->scale, h.scale);
    EXPECT_EQ(r->offset, h.offset);
    EXPECT_EQ(r->min, h.min);
    EXPECT_EQ(r->max, h.max);
    EXPECT_EQ(r->point_count(), 2u);
    EXPECT_EQ(r->waveform_data_start, h.waveform_data_start);
    EXPECT_EQ(r->points_by_return_64, h.points_by_return_64);
  }
}

TEST(LasHeader, SerializedFieldsSitAtSpecOffsets) {
  LasHeader h;
  h.version_minor = 4;
  h.header_size = 375;
  h.point_format_byte = 7;
  h.record_length = 36;
  h.point_count_64 = 0x0102030405060708ull;
  h.evlr_start = 999;
  h.evlr_count = 3;
  h.scale = {0.5, 0.25, 0.125};
  const auto b = SerializeLasHeader(h);
  EXPECT_EQ(std::memcmp(b.data(), "LASF", 4), 0);
  EXPECT_EQ(b[25], 4);
  EXPECT_EQ(b[104], 7);
  EXPECT_EQ(LoadLE<uint16_t>(b.data() + 94), 375);
  EXPECT_EQ(LoadLE<uint16_t>(b.data() + 105), 36);
  EXPECT_EQ(LoadLE<double>(b.data() + 139), 0.25);
  EXPECT_EQ(LoadLE<uint64_t>(b.data() + 235), 999u);
  EXPECT_EQ(LoadLE<uint32_t>(b.data() + 243), 3u);
  EXPECT_EQ(LoadLE<uint64_t>(b.data() + 247), 0x0102030405060708ull);
}

TEST(LasHeader, Las14PrefersThe64BitCountAndWarnsOnDisagreement) {
  HandHeader h;
  h.minor = 4;
  h.format = 6;
  h.record_length = 30;
  h.count = 2;
  std::string file = FileWith(h);
  testing::PutAt<uint32_t>(file, 107, 5);  // legacy count lies
  std::vector<std::string> w;
  auto r = Parse(file, &w);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->point_count(), 2u);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_THAT(w[0], HasSubstr("legacy point count 5"));
}

TEST(LasHeader, Las14WithOnlyTheLegacyCountUsesIt) {
  HandHeader h;
  h.minor = 4;
  h.format = 1;
  h.record_length = 28;
  h.count = 2;
  std::string file = FileWith(h);
  testing::PutAt<uint64_t>(file, 247, 0);
  auto r = Parse(file);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->point_count(), 2u);
}

TEST(LasHeader, RejectsANonLasFile) {
  ExpectError(Parse("PLY\nformat ascii 1.0\n"), ErrorCode::kInvalidData, "LASF");
  ExpectError(Parse(""), ErrorCode::kInvalidData, "LASF");
}

TEST(LasHeader, RejectsATruncatedHeader) {
  HandHeader h;
  h.count = 1;
  ExpectError(Parse(h.Bytes().substr(0, 100)), ErrorCode::kInvalidData, "truncated header");
  HandHeader h14;
  h14.minor = 4;
  h14.format = 6;
  h14.record_length = 30;
  ExpectError(Parse(h14.Bytes().substr(0, 300)), ErrorCode::kInvalidData, "375 bytes");
}

TEST(LasHeader, RejectsAbsurdHeaderSizes) {
  HandHeader h;
  h.count = 1;
  std::string small = FileWith(h);
  testing::PutAt<uint16_t>(small, 94, 100);
  ExpectError(Parse(small), ErrorCode::kInvalidData, "header size 100");
  std::string huge = FileWith(h);
  testing::PutAt<uint16_t>(huge, 94, 60000);
  ExpectError(Parse(huge), ErrorCode::kInvalidData, "60000");
}

TEST(LasHeader, RejectsPointDataOffsetOutsideTheFile) {
  HandHeader h;
  h.count = 1;
  std::string beyond = FileWith(h);
  testing::PutAt<uint32_t>(beyond, 96, 1u << 30);
  ExpectError(Parse(beyond), ErrorCode::kInvalidData, "beyond the end of the file");
  std::string inside = FileWith(h);
  testing::PutAt<uint32_t>(inside, 96, 10);
  ExpectError(Parse(inside), ErrorCode::kInvalidData, "inside the 227-byte header");
}

TEST(LasHeader, RejectsZeroAndNonFiniteScaleAndOffset) {
  HandHeader h;
  h.count = 1;
  const double bad[] = {0.0, std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity()};
  for (int axis = 0; axis < 3; ++axis) {
    for (double v : bad) {
      std::string f = FileWith(h);
      testing::PutAt<double>(f, 131 + 8 * axis, v);
      ExpectError(Parse(f), ErrorCode::kInvalidData, "byte " + std::to_string(131 + 8 * axis));
    }
    std::string f = FileWith(h);
    testing::PutAt<double>(f, 155 + 8 * axis, std::numeric_limits<double>::quiet_NaN());
    ExpectError(Parse(f), ErrorCode::kInvalidData, "offset is not finite");
  }
}

TEST(LasHeader, RejectsCountsThatLieBeforeAnyAllocation) {
  HandHeader h;
  h.count = 10;
  std::string f = FileWith(h);
  f.resize(f.size() - 1);  // one byte short of 10 records
  ExpectError(Parse(f), ErrorCode::kInvalidData, "declares 10 points");
  std::string absurd = FileWith(h);
  testing::PutAt<uint32_t>(absurd, 107, 0xFFFFFFFFu);
  ExpectError(Parse(absurd), ErrorCode::kInvalidData, "4294967295 points");
  HandHeader h14;
  h14.minor = 4;
  h14.format = 6;
  h14.record_length = 30;
  h14.count = 1;
  std::string f14 = FileWith(h14);
  testing::PutAt<uint64_t>(f14, 247, ~0ull);  // overflow of count * length must not wrap
  ExpectError(Parse(f14), ErrorCode::kInvalidData, "byte 247");
}

TEST(LasHeader, RejectsZeroPoints) {
  HandHeader h;
  h.count = 0;
  ExpectError(Parse(FileWith(h)), ErrorCode::kInvalidData, "no points");
}

TEST(LasHeader, RejectsUnknownFormatsVersionsAndShortRecords) {
  HandHeader h;
  h.count = 1;
  std::string f = FileWith(h);
  f[104] = 11;
  ExpectError(Parse(f), ErrorCode::kUnsupportedFormat, "format 11");
  std::string v = FileWith(h);
  v[24] = 2;
  ExpectError(Parse(v), ErrorCode::kUnsupportedFormat, "version 2.2");
  std::string v5 = FileWith(h);
  v5[25] = 5;
  ExpectError(Parse(v5), ErrorCode::kUnsupportedFormat, "version 1.5");
  std::string r = FileWith(h);
  testing::PutAt<uint16_t>(r, 105, 19);
  ExpectError(Parse(r), ErrorCode::kInvalidData, "record length 19");
}

TEST(LasHeader, LazPointFormatBitsGiveTheLazMessage) {
  for (uint8_t bits : {0x80, 0x40}) {
    HandHeader h;
    h.count = 1;
    std::string f = FileWith(h);
    f[104] = static_cast<char>(3 | bits);
    auto r = Parse(f);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::kUnsupportedFormat);
    EXPECT_THAT(r.error().message, HasSubstr("scan.las: LAZ (LASzip-compressed LAS) is not supported yet"));
    EXPECT_THAT(r.error().message, HasSubstr("laszip -i f.laz -o f.las"));
  }
}

TEST(LasHeader, WarnsWhenTheFormatIsNewerThanTheVersion) {
  HandHeader h;
  h.minor = 2;
  h.format = 6;
  h.record_length = 30;
  h.count = 1;
  std::vector<std::string> w;
  auto r = Parse(FileWith(h), &w);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(w.size(), 1u);
  EXPECT_THAT(w[0], HasSubstr("not defined in LAS 1.2"));
}

}  // namespace
}  // namespace asbuilt::io::las
