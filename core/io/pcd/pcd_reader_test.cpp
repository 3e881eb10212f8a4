#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/io/base/endian.h"
#include "core/io/pcd/lzf.h"
#include "core/io/pcd/pcd_format.h"
#include "tests/support/test_clouds.h"
#include "tests/support/test_support.h"

namespace asbuilt::io {
namespace {

using asbuilt::testing::TempDir;
using asbuilt::testing::WriteFile;
using testing::ExpectFileError;

std::string Floats(std::initializer_list<float> values) {
  std::string out;
  for (float v : values) out.append(reinterpret_cast<const char*>(&v), 4);
  return out;
}

std::string Header(const std::string& fields, const std::string& size, const std::string& type,
                   const std::string& count, uint64_t width, uint64_t height, const std::string& data,
                   const std::string& viewpoint = "0 0 0 1 0 0 0") {
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " + size +
         "\nTYPE " + type + "\nCOUNT " + count + "\nWIDTH " + std::to_string(width) + "\nHEIGHT " +
         std::to_string(height) + "\nVIEWPOINT " + viewpoint + "\nPOINTS " + std::to_string(width * height) +
         "\nDATA " + data + "\n";
}

std::string XyzHeader(uint64_t width, uint64_t height, const std::string& data) {
  return Header("x y z", "4 4 4", "F F F", "1 1 1", width, height, data);
}

// PCL's binary_compressed body for field-major bytes.
std::string CompressedBody(const std::string& soa) {
  const auto packed = LzfCompress(std::span(reinterpret_cast<const uint8_t*>(soa.data()), soa.size()));
  std::string out(8, '\0');
  StoreLE<uint32_t>(reinterpret_cast<uint8_t*>(out.data()), static_cast<uint32_t>(packed.size()));
  StoreLE<uint32_t>(reinterpret_cast<uint8_t*>(out.data()) + 4, static_cast<uint32_t>(soa.size()));
  out.append(reinterpret_cast<const char*>(packed.data()), packed.size());
  return out;
}

Result<ReadResult> ReadText(const TempDir& dir, const std::string& content, const ReadOptions& options = {}) {
  WriteFile(dir.File("t.pcd"), content);
  return ReadPcd(dir.File("t.pcd"), options);
}

void ExpectError(const std::string& content, ErrorCode code, const std::string& reason_part,
                 const ReadOptions& options = {}) {
  TempDir dir;
  auto r = ReadText(dir, content, options);
  ASSERT_FALSE(r.ok()) << "accepted:\n" << content.substr(0, 400);
  ExpectFileError(r.error(), dir.File("t.pcd"), code);
  EXPECT_NE(r.error().message.find(reason_part), std::string::npos) << r.error().message;
}

TEST(PcdReader, AsciiWithPaddingCountsAndBothRgbSpellings) {
  TempDir dir;
  // rgb written as PCL does (integer of the bits), and as a float denormal.
  uint32_t bits = 0x00102030;
  float as_float;
  std::memcpy(&as_float, &bits, 4);
  char float_text[64];
  std::snprintf(float_text, sizeof(float_text), "%.9g", static_cast<double>(as_float));
  auto r = ReadText(dir, Header("x y z _ rgb moment intensity label object_id", "4 4 4 1 4 4 2 4 4",
                                "F F F U F F U U I", "1 1 1 2 1 2 1 1 1", 2, 1, "ascii") +
                             "1 2 3 0 0 " + std::to_string(bits) + " 0.5 0.25 700 4294967295 -1\n" +
                             "4 5 6 0 0 " + float_text + " 1 2 65535 3 9\n\n");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const PointCloud& c = r->cloud;
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.positions()[1], Eigen::Vector3f(4, 5, 6));
  EXPECT_EQ(c.colors()[0], (Rgb16{0x10 * 257, 0x20 * 257, 0x30 * 257}));
  EXPECT_EQ(c.colors()[1], c.colors()[0]);
  EXPECT_EQ(c.intensity(), (std::vector<float>{700, 65535}));
  EXPECT_EQ(c.labels(), (std::vector<int32_t>{-1, 3}));
  EXPECT_EQ(c.object_ids(), (std::vector<int32_t>{-1, 9}));
  ASSERT_NE(c.FindField("moment_1"), nullptr);
  EXPECT_EQ(c.FindField("moment_1")->Get(1), 2.0);
  EXPECT_EQ(r->report.kept_fields, (std::vector<std::string>{"moment_0", "moment_1"}));
  EXPECT_EQ(r->report.format, "pcd 0.7 ascii");
}

TEST(PcdReader, BinaryWithNormalsCurvatureAndExtras) {
  TempDir dir;
  std::string body;
  for (int i = 0; i < 3; ++i) {
    body += Floats({float(i), 1, 2, 0, 0, 1, 0.01f * i});
    const double t = 1e9 + i;
    body.append(reinterpret_cast<const char*>(&t), 8);
    const uint8_t ring = static_cast<uint8_t>(i + 7);
    body.append(reinterpret_cast<const char*>(&ring), 1);
  }
  auto r = ReadText(dir, Header("x y z normal_x normal_y normal_z curvature time ring", "4 4 4 4 4 4 4 8 1",
                                "F F F F F F F F U", "1 1 1 1 1 1 1 1 1", 3, 1, "binary") + body);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->cloud.size(), 3u);
  EXPECT_EQ(r->cloud.normals()[2], Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(r->cloud.curvature()[2], 0.02f);
  EXPECT_EQ(r->cloud.FindField("time")->Get(2), 1e9 + 2);
  EXPECT_EQ(r->cloud.FindField("ring")->type(), ScalarType::kUInt8);
  EXPECT_EQ(r->cloud.FindField("ring")->Get(1), 8.0);
}

TEST(PcdReader, OrganizedNanPointsAreDroppedAndCountedWhateverThePolicy) {
  const float nan = NAN;
  const std::string soa = Floats({1, nan, 3, nan, 5, nan, 7, nan, 9, nan, 11, nan});  // x[4] y[4] z[4]
  std::string aos;
  for (int i = 0; i < 4; ++i) aos += soa.substr(4 * i, 4) + soa.substr(16 + 4 * i, 4) + soa.substr(32 + 4 * i, 4);
  const std::string ascii = "1 5 9\nnan nan nan\n3 7 11\nnan nan nan\n";
  for (const std::string& file : {XyzHeader(2, 2, "binary") + aos, XyzHeader(2, 2, "binary_compressed") + CompressedBody(soa),
                                  XyzHeader(2, 2, "ascii") + ascii}) {
    TempDir dir;
    auto r = ReadText(dir, file);  // default policy kError
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->cloud.size(), 2u);
    EXPECT_EQ(r->report.non_finite_dropped, 2u);
    EXPECT_EQ(r->report.declared_points, 4u);
    EXPECT_EQ(r->cloud.positions()[1], Eigen::Vector3f(3, 7, 11));
  }
}

TEST(PcdReader, UnorganizedNanFollowsThePolicy) {
  const std::string file = XyzHeader(3, 1, "binary") + Floats({1, 2, 3, NAN, 0, 0, 4, 5, 6});
  ExpectError(file, ErrorCode::kInvalidData, "point 1");
  TempDir dir;
  ReadOptions o;
  o.non_finite = NonFinitePolicy::kDrop;
  auto r = ReadText(dir, file, o);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.size(), 2u);
  EXPECT_EQ(r->report.non_finite_dropped, 1u);
  // The byte offset is that of the faulty point's record.
  TempDir dir2;
  auto e = ReadText(dir2, file);
  const size_t header_size = XyzHeader(3, 1, "binary").size();
  EXPECT_NE(e.error().message.find("byte " + std::to_string(header_size + 12)), std::string::npos)
      << e.error().message;
}

TEST(PcdReader, OrganizedInfIsNotANoReturnMarker) {
  ExpectError(XyzHeader(1, 2, "ascii") + "1 2 3\ninf 0 0\n", ErrorCode::kInvalidData, "not finite");
}

TEST(PcdReader, AllNanIsNoPoints) {
  ExpectError(XyzHeader(1, 2, "ascii") + "nan nan nan\nnan nan nan\n", ErrorCode::kInvalidData, "no points");
}

TEST(PcdReader, ViewpointIsReportedNotApplied) {
  TempDir dir;
  auto r = ReadText(dir, Header("x y z", "4 4 4", "F F F", "1 1 1", 1, 1, "ascii", "1 2 3 0 1 0 0") + "1 2 3\n");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.positions()[0], Eigen::Vector3f(1, 2, 3));
  ASSERT_EQ(r->report.warnings.size(), 1u);
  EXPECT_NE(r->report.warnings[0].find("sensor pose"), std::string::npos);
}

TEST(PcdReader, CompressedWithPaddingAndDoubles) {
  // Field-major: x (F 8) [2], y [2], z [2], _ (2 bytes) [2], label (U 4) [2].
  std::string soa;
  for (double v : {500000.125, 500001.5, 4000000.25, 4000002.0, 10.0, 11.0}) soa.append(reinterpret_cast<const char*>(&v), 8);
  soa += std::string(4, '\x55');
  for (uint32_t v : {7u, 8u}) soa.append(reinterpret_cast<const char*>(&v), 4);
  TempDir dir;
  auto r = ReadText(dir, Header("x y z _ label", "8 8 8 2 4", "F F F U U", "1 1 1 1 1", 2, 1, "binary_compressed") +
                             CompressedBody(soa));
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_NEAR(r->cloud.GlobalPosition(0).x(), 500000.125, 1e-9);
  EXPECT_NEAR(r->cloud.GlobalPosition(1).y(), 4000002.0, 1e-9);
  EXPECT_EQ(r->cloud.labels(), (std::vector<int32_t>{7, 8}));
}

TEST(PcdReader, Cancel) {
  TempDir dir;
  ReadOptions o;
  o.progress = Progress([](std::string_view, double) { return false; });
  auto r = ReadText(dir, XyzHeader(1, 1, "ascii") + "1 2 3\n", o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kCancelled);
}

// --- broken files -----------------------------------------------------------

TEST(PcdReaderBroken, CountsThatLieAreCaughtBeforeAllocating) {
  ExpectError(XyzHeader(1000000000, 1000, "binary") + Floats({1, 2, 3}), ErrorCode::kInvalidData, "only 12 bytes");
  ExpectError(XyzHeader(3, 1, "binary") + Floats({1, 2, 3, 4, 5}), ErrorCode::kInvalidData, "only 20 bytes");
  ExpectError(XyzHeader(1000000, 1, "ascii") + "1 2 3\n", ErrorCode::kInvalidData, "bytes of data follow");
  ExpectError(XyzHeader(0, 1, "binary"), ErrorCode::kInvalidData, "no points");
}

TEST(PcdReaderBroken, CompressedFaults) {
  const std::string soa = Floats({1, 2, 3, 4, 5, 6});
  const std::string good = CompressedBody(soa);
  const std::string head = XyzHeader(2, 1, "binary_compressed");
  ExpectError(head + good.substr(0, 5), ErrorCode::kInvalidData, "no binary_compressed size words");
  ExpectError(head + good.substr(0, good.size() - 3), ErrorCode::kInvalidData, "truncated");
  ExpectError(XyzHeader(3, 1, "binary_compressed") + good, ErrorCode::kInvalidData, "uncompressed bytes");
  ExpectError(head + good + "zz", ErrorCode::kInvalidData, "2 bytes more than the header declares");
  // PCL pads its files with zeros: accepted.
  TempDir dir;
  auto padded = ReadText(dir, head + good + std::string(3913, '\0'));
  ASSERT_TRUE(padded.ok()) << padded.error().message;
  EXPECT_EQ(padded->cloud.size(), 2u);
  ExpectError(head + good + std::string(3913, '\0') + "x", ErrorCode::kInvalidData, "not PCL's zero padding");
  // Sizes claiming a 1000x expansion.
  std::string absurd = XyzHeader(1000, 1, "binary_compressed");
  std::string body(8, '\0');
  StoreLE<uint32_t>(reinterpret_cast<uint8_t*>(body.data()), 10);
  StoreLE<uint32_t>(reinterpret_cast<uint8_t*>(body.data()) + 4, 12000);
  ExpectError(absurd + body + std::string(10, '\0'), ErrorCode::kInvalidData, "cannot expand");
  // A reference pointing before the start of the output.
  std::string corrupt = good;
  corrupt[8] = static_cast<char>(0xE0);
  ExpectError(head + corrupt, ErrorCode::kInvalidData, "corrupt binary_compressed");
}

TEST(PcdReaderBroken, AsciiFaults) {
  const std::string head = XyzHeader(2, 1, "ascii");
  ExpectError(head + "1 2 3\n4 5 6\n7 8 9\n", ErrorCode::kInvalidData,
              "file has more data than the 2 points the header declares");
  ExpectError(head + "1 2 3\n4 5           \n", ErrorCode::kInvalidData, "line has 2 values");
  ExpectError(head + "1 2 3\n4 5 6 7\n", ErrorCode::kInvalidData, "line has 4 values");
  ExpectError(head + "1 2 3\n4 x 6\n", ErrorCode::kInvalidData, "'x' is not a valid F 4 value");
  ExpectError(head + "1 2 3\n\n\n\n\n\n", ErrorCode::kInvalidData, "truncated");
  TempDir dir;
  auto ok = ReadText(dir, head + "1 2 3\n4 5 6\n  \n\t\n");
  EXPECT_TRUE(ok.ok()) << ok.error().message;
}

TEST(PcdReaderBroken, BinaryTrailingGarbageAndMissingFields) {
  ExpectError(XyzHeader(1, 1, "binary") + Floats({1, 2, 3}) + "x", ErrorCode::kInvalidData, "1 bytes more");
  ExpectError(Header("x y", "4 4", "F F", "1 1", 1, 1, "binary") + Floats({1, 2}), ErrorCode::kInvalidData,
              "no 'z' field");
  ExpectError("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA lzma\n",
              ErrorCode::kUnsupportedFormat, "lzma");
}

TEST(PcdReaderBroken, PlyFileIsRejected) {
  ExpectError("ply\nformat ascii 1.0\nelement vertex 1\n", ErrorCode::kInvalidData, "not a PCD file");
}

// --- real files from PCL's test folder (skipped without ASBUILT_REAL_DATA) ---

struct RealCloud {
  const char* file;
  const char* data;
  uint64_t points;   // POINTS in the header
  bool organized;
  bool colour;
};

TEST(PcdReaderReal, PclTestClouds) {
  const RealCloud kClouds[] = {
      {"lamppost.pcd", "ascii", 1771, false, false},
      {"milk.pcd", "binary_compressed", 13704, false, false},
      {"noisy_slice_displaced.pcd", "binary_compressed", 3782, false, false},
      {"office1.pcd", "binary_compressed", 307200, true, true},
      {"sac_plane_test.pcd", "ascii", 3283, false, false},
      {"table_scene_mug_stereo_textured.pcd", "binary_compressed", 307200, true, true},
  };
  for (const auto& rc : kClouds) {
    SCOPED_TRACE(rc.file);
    const auto path = asbuilt::testing::RealDataFile(std::string("pcl-test-clouds/") + rc.file);
    if (!path) GTEST_SKIP() << "ASBUILT_REAL_DATA not set or lacks pcl-test-clouds/";
    auto r = ReadPcd(path->string());
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->report.format, std::string("pcd 0.7 ") + rc.data);
    EXPECT_EQ(r->report.declared_points, rc.points);
    EXPECT_EQ(r->report.points_read + r->report.non_finite_dropped, rc.points);
    if (rc.organized) {
      // Stereo/Kinect frames: a good share of pixels have no return, but not all.
      EXPECT_GT(r->report.non_finite_dropped, 0u);
      EXPECT_GT(r->report.points_read, rc.points / 4);
    } else {
      EXPECT_EQ(r->report.non_finite_dropped, 0u);
    }
    EXPECT_TRUE(r->cloud.Validate().ok());
    EXPECT_EQ(r->cloud.has_colors(), rc.colour);
    // Sensor-range coordinates: within 100 m of the sensor.
    const Bounds3d b = r->cloud.GlobalBounds();
    EXPECT_LT(b.min.cwiseAbs().maxCoeff(), 100.0);
    EXPECT_LT(b.max.cwiseAbs().maxCoeff(), 100.0);
  }
}

TEST(PcdReaderReal, SacPlaneTestHasNormalsAndCurvature) {
  ASBUILT_REQUIRE_REAL_DATA(path, "pcl-test-clouds/sac_plane_test.pcd");
  auto r = ReadPcd(path.string());
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE(r->cloud.has_normals());
  ASSERT_TRUE(r->cloud.has_curvature());
  // Its normals are unit vectors (PCL's NormalEstimation output), except a
  // few NaN ones where the estimation had too few neighbours; those are kept.
  size_t nan_normals = 0;
  for (const auto& n : r->cloud.normals()) {
    if (n.hasNaN()) {
      ++nan_normals;
      continue;
    }
    ASSERT_NEAR(n.norm(), 1.0f, 1e-4f);
  }
  EXPECT_LT(nan_normals, r->cloud.size() / 100);
  // The first point as printed in the file.
  EXPECT_NEAR(r->cloud.GlobalPosition(0).x(), 1.068, 1e-6);
  EXPECT_NEAR(r->cloud.GlobalPosition(0).y(), 0.094720997, 1e-6);
  EXPECT_NEAR(r->cloud.curvature()[0], 0.021525998f, 1e-7f);
}

}  // namespace
}  // namespace asbuilt::io
