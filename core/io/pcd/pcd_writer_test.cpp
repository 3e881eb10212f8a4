#include <gtest/gtest.h>

#include "core/io/pcd/pcd_format.h"
#include "core/io/base/point_record_encoder.h"
#include "tests/support/test_clouds.h"
#include "tests/support/test_support.h"

namespace asbuilt::io {
namespace {

using asbuilt::testing::ReadFile;
using asbuilt::testing::TempDir;
using testing::ExpectFieldBitExact;
using testing::ExpectPositionsNear;
using testing::MakeTestCloud;

struct Case {
  Encoding encoding;
  CoordinatePrecision precision;
  const char* name;
};

class PcdRoundTrip : public ::testing::TestWithParam<Case> {};

TEST_P(PcdRoundTrip, KeepsEveryChannel) {
  TempDir dir;
  const std::string path = dir.File("cloud.pcd");
  const PointCloud cloud = MakeTestCloud(3000);
  WriteOptions w;
  w.encoding = GetParam().encoding;
  w.precision = GetParam().precision;
  ASSERT_TRUE(WritePcd(path, cloud, w).ok());
  auto read = ReadPcd(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  const PointCloud& back = read->cloud;
  ASSERT_EQ(back.size(), cloud.size());
  if (GetParam().precision == CoordinatePrecision::kFloat32) {
    const float y = 4000100.0f;  // forced float32: half its step at y = 4e6 m
    ExpectPositionsNear(cloud, back, 0.5 * (std::nextafter(y, 1e30f) - y));
  } else {
    ExpectPositionsNear(cloud, back, 4000200.0 * 1e-9);
  }
  EXPECT_EQ(back.normals(), cloud.normals());
  EXPECT_EQ(back.curvature(), cloud.curvature());
  EXPECT_EQ(back.intensity(), cloud.intensity());
  EXPECT_EQ(back.labels(), cloud.labels());
  EXPECT_EQ(back.object_ids(), cloud.object_ids());
  // Packed rgb holds 8 bits per channel: each comes back as its rounded 8-bit value.
  ASSERT_EQ(back.colors().size(), cloud.colors().size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Rgb16& c = cloud.colors()[i];
    ASSERT_EQ(back.colors()[i], (Rgb16{static_cast<uint16_t>(Color16To8(c.r) * 257),
                                       static_cast<uint16_t>(Color16To8(c.g) * 257),
                                       static_cast<uint16_t>(Color16To8(c.b) * 257)}));
  }
  for (const char* f : {"alpha", "quality", "gps_time", "ring", "flags"}) ExpectFieldBitExact(cloud, back, f);
  EXPECT_EQ(back.coordinate_system().crs, "EPSG:32633");
  EXPECT_TRUE(read->report.warnings.empty());
}

INSTANTIATE_TEST_SUITE_P(
    Encodings, PcdRoundTrip,
    ::testing::Values(Case{Encoding::kBinary, CoordinatePrecision::kAuto, "binary_auto"},
                      Case{Encoding::kBinary, CoordinatePrecision::kFloat32, "binary_float"},
                      Case{Encoding::kAscii, CoordinatePrecision::kAuto, "ascii_auto"},
                      Case{Encoding::kAscii, CoordinatePrecision::kFloat32, "ascii_float"},
                      Case{Encoding::kBinaryCompressed, CoordinatePrecision::kAuto, "compressed_auto"},
                      Case{Encoding::kBinaryCompressed, CoordinatePrecision::kFloat32, "compressed_float"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(PcdWriter, EightBitColoursRoundTripExactly) {
  TempDir dir;
  const PointCloud cloud = MakeTestCloud(200, 10, 20, 30, /*eight_bit=*/true);
  for (Encoding e : {Encoding::kBinary, Encoding::kAscii, Encoding::kBinaryCompressed}) {
    WriteOptions w;
    w.encoding = e;
    ASSERT_TRUE(WritePcd(dir.File("c.pcd"), cloud, w).ok());
    auto read = ReadPcd(dir.File("c.pcd"));
    ASSERT_TRUE(read.ok()) << read.error().message;
    EXPECT_EQ(read->cloud.colors(), cloud.colors());
    ExpectPositionsNear(cloud, read->cloud, 0.0005);  // local cloud: float32, 0.5 mm
  }
}

TEST(PcdWriter, HeaderFollowsPclConventions) {
  TempDir dir;
  const std::string path = dir.File("h.pcd");
  ASSERT_TRUE(WritePcd(path, MakeTestCloud(5)).ok());
  const std::string text = ReadFile(path);
  EXPECT_EQ(text.rfind("# .PCD v0.7 - Point Cloud Data file format\n", 0), 0u);
  EXPECT_NE(text.find("16-bit channels reduced to 8 bits"), std::string::npos);
  EXPECT_NE(text.find("FIELDS x y z normal_x normal_y normal_z curvature rgb intensity label object_id "
                      "alpha quality gps_time ring flags\n"),
            std::string::npos);
  EXPECT_NE(text.find("SIZE 8 8 8 4 4 4 4 4 4 4 4 1 4 8 2 4\n"), std::string::npos);
  EXPECT_NE(text.find("TYPE F F F F F F F F F U I U F F I U\n"), std::string::npos);
  EXPECT_NE(text.find("WIDTH 5\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 5\nDATA binary\n"), std::string::npos);
  // In ascii PCL declares the packed colour U 4 and prints its integer.
  WriteOptions ascii;
  ascii.encoding = Encoding::kAscii;
  ASSERT_TRUE(WritePcd(path, MakeTestCloud(5), ascii).ok());
  EXPECT_NE(ReadFile(path).find("TYPE F F F F F F F U F U I U F F I U\n"), std::string::npos);
}

TEST(PcdWriter, CompressedIsSmallerForSmoothData) {
  TempDir dir;
  PointCloud cloud;
  for (int i = 0; i < 20000; ++i) cloud.AddGlobal({0.001 * (i % 100), 0.001 * (i / 100), 1.0});
  WriteOptions w;
  ASSERT_TRUE(WritePcd(dir.File("b.pcd"), cloud, w).ok());
  w.encoding = Encoding::kBinaryCompressed;
  ASSERT_TRUE(WritePcd(dir.File("c.pcd"), cloud, w).ok());
  EXPECT_LT(std::filesystem::file_size(dir.File("c.pcd")), std::filesystem::file_size(dir.File("b.pcd")) / 2);
  auto read = ReadPcd(dir.File("c.pcd"));
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->cloud.positions(), cloud.positions());
}

TEST(PcdWriter, RefusesBigEndianAndEmptyCloud) {
  TempDir dir;
  WriteOptions w;
  w.encoding = Encoding::kBinaryBigEndian;
  auto be = WritePcd(dir.File("x.pcd"), MakeTestCloud(2), w);
  ASSERT_FALSE(be.ok());
  EXPECT_EQ(be.error().code, ErrorCode::kInvalidArgument);
  auto empty = WritePcd(dir.File("x.pcd"), PointCloud());
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().code, ErrorCode::kInvalidArgument);
  EXPECT_FALSE(std::filesystem::exists(dir.File("x.pcd")));
}

TEST(PcdWriter, CancelLeavesNoFile) {
  TempDir dir;
  for (Encoding e : {Encoding::kBinary, Encoding::kBinaryCompressed}) {
    WriteOptions w;
    w.encoding = e;
    w.progress = Progress([](std::string_view, double) { return false; });
    auto s = WritePcd(dir.File("c.pcd"), MakeTestCloud(10), w);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().code, ErrorCode::kCancelled);
    EXPECT_FALSE(std::filesystem::exists(dir.File("c.pcd")));
  }
}

}  // namespace
}  // namespace asbuilt::io
