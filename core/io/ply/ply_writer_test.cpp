#include <gtest/gtest.h>

#include "core/io/ply/ply_format.h"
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

class PlyRoundTrip : public ::testing::TestWithParam<Case> {};

TEST_P(PlyRoundTrip, KeepsEveryChannel) {
  TempDir dir;
  const std::string path = dir.File("cloud.ply");
  const PointCloud cloud = MakeTestCloud(2000);
  WriteOptions w;
  w.encoding = GetParam().encoding;
  w.precision = GetParam().precision;
  ASSERT_TRUE(WritePly(path, cloud, w).ok());
  auto read = ReadPly(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  const PointCloud& back = read->cloud;
  ASSERT_EQ(back.size(), cloud.size());
  EXPECT_EQ(read->report.points_read, cloud.size());
  if (GetParam().precision == CoordinatePrecision::kFloat32) {
    // Forced float32 stores global coordinates: at y = 4 000 000 m its step is
    // 0.25 m, so the file cannot do better than half of that (hence kAuto).
    const float y = 4000100.0f;
    ExpectPositionsNear(cloud, back, 0.5 * (std::nextafter(y, 1e30f) - y));
  } else {
    // float64 (chosen by kAuto for a georeferenced cloud): exact to 1e-9 relative.
    ExpectPositionsNear(cloud, back, 4000200.0 * 1e-9);
  }
  EXPECT_EQ(back.normals(), cloud.normals());
  EXPECT_EQ(back.colors(), cloud.colors());  // 16-bit colours go out as ushort
  EXPECT_EQ(back.intensity(), cloud.intensity());
  EXPECT_EQ(back.curvature(), cloud.curvature());
  EXPECT_EQ(back.labels(), cloud.labels());
  EXPECT_EQ(back.object_ids(), cloud.object_ids());
  for (const char* f : {"alpha", "quality", "gps_time", "ring", "flags"}) ExpectFieldBitExact(cloud, back, f);
  EXPECT_EQ(read->report.kept_fields, (std::vector<std::string>{"alpha", "quality", "gps_time", "ring", "flags"}));
  EXPECT_EQ(back.coordinate_system().crs, "EPSG:32633");
  EXPECT_EQ(back.coordinate_system().unit, LengthUnit::kMetre);
}

INSTANTIATE_TEST_SUITE_P(
    Encodings, PlyRoundTrip,
    ::testing::Values(Case{Encoding::kBinary, CoordinatePrecision::kAuto, "binary_auto"},
                      Case{Encoding::kBinary, CoordinatePrecision::kFloat32, "binary_float"},
                      Case{Encoding::kBinaryBigEndian, CoordinatePrecision::kAuto, "big_endian_auto"},
                      Case{Encoding::kBinaryBigEndian, CoordinatePrecision::kFloat32, "big_endian_float"},
                      Case{Encoding::kAscii, CoordinatePrecision::kAuto, "ascii_auto"},
                      Case{Encoding::kAscii, CoordinatePrecision::kFloat32, "ascii_float"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(PlyWriter, LocalCloudInFloatKeepsMillimetres) {
  // Within 8 km of zero float32 keeps 0.5 mm, and kAuto picks it.
  TempDir dir;
  const PointCloud cloud = MakeTestCloud(500, 1234.5, -2345.25, 10.0);
  for (Encoding e : {Encoding::kBinary, Encoding::kAscii, Encoding::kBinaryBigEndian}) {
    WriteOptions w;
    w.encoding = e;
    const std::string path = dir.File("local.ply");
    ASSERT_TRUE(WritePly(path, cloud, w).ok());
    EXPECT_NE(ReadFile(path).find("property float x\n"), std::string::npos);
    auto read = ReadPly(path);
    ASSERT_TRUE(read.ok()) << read.error().message;
    ExpectPositionsNear(cloud, read->cloud, 0.0005);
  }
}

TEST(PlyWriter, GeoreferencedAutoWritesDoubleAndEightBitColoursAsUchar) {
  TempDir dir;
  const std::string path = dir.File("geo.ply");
  const PointCloud cloud = MakeTestCloud(100, 500000, 4000000, 100, /*eight_bit=*/true);
  ASSERT_TRUE(WritePly(path, cloud).ok());
  const std::string text = ReadFile(path);
  EXPECT_NE(text.find("property double x\n"), std::string::npos);
  EXPECT_NE(text.find("property uchar red\n"), std::string::npos);
  EXPECT_NE(text.find("property int label\n"), std::string::npos);
  EXPECT_NE(text.find("property int object_id\n"), std::string::npos);
  EXPECT_NE(text.find("comment crs EPSG:32633\n"), std::string::npos);
  EXPECT_NE(text.find("comment units metre\n"), std::string::npos);
  auto read = ReadPly(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->cloud.colors(), cloud.colors());
}

TEST(PlyWriter, SixteenBitColoursAsUshort) {
  TempDir dir;
  const std::string path = dir.File("c16.ply");
  ASSERT_TRUE(WritePly(path, MakeTestCloud(10)).ok());
  EXPECT_NE(ReadFile(path).find("property ushort red\n"), std::string::npos);
}

TEST(PlyWriter, AsciiUsesShortestRoundTripNumbers) {
  TempDir dir;
  const std::string path = dir.File("a.ply");
  PointCloud cloud;
  cloud.AddGlobal({0.1, 2.5, -3});
  cloud.intensity() = {0.3f};
  WriteOptions w;
  w.encoding = Encoding::kAscii;
  ASSERT_TRUE(WritePly(path, cloud, w).ok());
  const std::string text = ReadFile(path);
  EXPECT_NE(text.find("end_header\n0.1 2.5 -3 0.3\n"), std::string::npos) << text;
}

TEST(PlyWriter, ExtraFieldNamesAreMadeSafeAndUnique) {
  TempDir dir;
  const std::string path = dir.File("n.ply");
  PointCloud cloud;
  cloud.AddGlobal({1, 2, 3});
  cloud.intensity() = {1.0f};
  cloud.AddField("intensity", ScalarType::kFloat32).Set(0, 7.0);  // clashes with the channel
  cloud.AddField("my field", ScalarType::kInt8).Set(0, -3);
  cloud.AddField("big", ScalarType::kInt64).Set(0, 123456789.0);  // PLY has no int64
  ASSERT_TRUE(WritePly(path, cloud).ok());
  auto read = ReadPly(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  ASSERT_NE(read->cloud.FindField("intensity_2"), nullptr);
  EXPECT_EQ(read->cloud.FindField("intensity_2")->Get(0), 7.0);
  ASSERT_NE(read->cloud.FindField("my_field"), nullptr);
  EXPECT_EQ(read->cloud.FindField("my_field")->Get(0), -3.0);
  ASSERT_NE(read->cloud.FindField("big"), nullptr);
  EXPECT_EQ(read->cloud.FindField("big")->type(), ScalarType::kFloat64);
  EXPECT_EQ(read->cloud.FindField("big")->Get(0), 123456789.0);
}

TEST(PlyWriter, RefusesEmptyCloudAndCompressedEncoding) {
  TempDir dir;
  const std::string path = dir.File("e.ply");
  auto empty = WritePly(path, PointCloud());
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().code, ErrorCode::kInvalidArgument);
  WriteOptions w;
  w.encoding = Encoding::kBinaryCompressed;
  auto compressed = WritePly(path, MakeTestCloud(3), w);
  ASSERT_FALSE(compressed.ok());
  EXPECT_EQ(compressed.error().code, ErrorCode::kInvalidArgument);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(PlyWriter, RefusesInconsistentCloud) {
  TempDir dir;
  PointCloud cloud = MakeTestCloud(5);
  cloud.labels().pop_back();
  auto s = WritePly(dir.File("bad.ply"), cloud);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("labels"), std::string::npos);
}

TEST(PlyWriter, UnwritableFolderIsIoError) {
  auto s = WritePly("/nonexistent-folder/x.ply", MakeTestCloud(3));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kIoError);
}

TEST(PlyWriter, CancelLeavesNoFile) {
  TempDir dir;
  const std::string path = dir.File("c.ply");
  WriteOptions w;
  w.progress = Progress([](std::string_view, double) { return false; });
  auto s = WritePly(path, MakeTestCloud(100), w);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kCancelled);
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace asbuilt::io
