#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/io/base/endian.h"
#include "core/io/ply/ply_format.h"
#include "core/io/ply/ply_header.h"
#include "tests/support/test_clouds.h"
#include "tests/support/test_support.h"

namespace asbuilt::io {
namespace {

using asbuilt::testing::TempDir;
using asbuilt::testing::WriteFile;
using testing::ExpectFileError;

// Appends binary values in the chosen byte order (for hand-made files).
class Bytes {
 public:
  explicit Bytes(bool big_endian = false) : big_endian_(big_endian) {}
  template <typename T>
  Bytes& Put(T v) {
    uint8_t b[sizeof(T)];
    if (big_endian_) StoreBE(b, v); else StoreLE(b, v);
    data_.append(reinterpret_cast<const char*>(b), sizeof(T));
    return *this;
  }
  const std::string& str() const { return data_; }

 private:
  bool big_endian_;
  std::string data_;
};

Result<ReadResult> ReadText(const TempDir& dir, const std::string& content,
                            const ReadOptions& options = {}) {
  const std::string path = dir.File("t.ply");
  WriteFile(path, content);
  return ReadPly(path, options);
}

void ExpectError(const std::string& content, ErrorCode code, const std::string& reason_part,
                 const ReadOptions& options = {}) {
  TempDir dir;
  auto r = ReadText(dir, content, options);
  ASSERT_FALSE(r.ok()) << "accepted:\n" << content.substr(0, 300);
  ExpectFileError(r.error(), dir.File("t.ply"), code);
  EXPECT_NE(r.error().message.find(reason_part), std::string::npos) << r.error().message;
}

// Every type name, properties in an unusual order.
const char* kShuffledHeader =
    "property uchar blue\n"
    "property float32 z\n"
    "property double x\n"
    "property int16 ring\n"
    "property uint8 green\n"
    "property float y\n"
    "property char c\n"
    "property ushort us\n"
    "property uint u\n"
    "property int32 reflectance\n"
    "property float64 d\n"
    "property uchar red\n"
    "property float nz\n"
    "property int8 i8\n"
    "property float nx\n"
    "property short s\n"
    "property float ny\n"
    "property uint16 u16\n"
    "property int scalar_label\n"
    "property uint32 u32\n";

std::string ShuffledBinary(bool big_endian, double x) {
  Bytes b(big_endian);
  for (int i = 0; i < 2; ++i) {
    b.Put<uint8_t>(200)                // blue
        .Put<float>(100.25f + i)       // z
        .Put<double>(x + i)            // x
        .Put<int16_t>(-7)              // ring
        .Put<uint8_t>(100)             // green
        .Put<float>(-2.5f)             // y
        .Put<int8_t>(-100)             // c
        .Put<uint16_t>(65000)          // us
        .Put<uint32_t>(4000000000u)    // u
        .Put<int32_t>(42)              // reflectance -> intensity
        .Put<double>(1.0 / 3.0)        // d
        .Put<uint8_t>(255)             // red
        .Put<float>(1.0f)              // nz
        .Put<int8_t>(5)                // i8
        .Put<float>(0.0f)              // nx
        .Put<int16_t>(-300)            // s
        .Put<float>(0.0f)              // ny
        .Put<uint16_t>(12345)          // u16
        .Put<int32_t>(i == 0 ? 7 : -1)  // scalar_label
        .Put<uint32_t>(17);            // u32
  }
  return b.str();
}

void ExpectShuffledValues(const ReadResult& r, double x) {
  const PointCloud& c = r.cloud;
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(c.GlobalPosition(0).x(), x, 1e-3);
  EXPECT_NEAR(c.GlobalPosition(1).x(), x + 1, 1e-3);
  EXPECT_NEAR(c.GlobalPosition(0).y(), -2.5, 1e-6);
  EXPECT_NEAR(c.GlobalPosition(1).z(), 101.25, 1e-5);
  EXPECT_EQ(c.colors()[0], (Rgb16{255 * 257, 100 * 257, 200 * 257}));
  EXPECT_EQ(c.normals()[0], Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(c.intensity()[0], 42.0f);
  EXPECT_EQ(c.labels(), (std::vector<int32_t>{7, -1}));
  const struct { const char* name; ScalarType type; double value; } kExtras[] = {
      {"ring", ScalarType::kInt16, -7},        {"c", ScalarType::kInt8, -100},
      {"us", ScalarType::kUInt16, 65000},      {"u", ScalarType::kUInt32, 4000000000.0},
      {"d", ScalarType::kFloat64, 1.0 / 3.0},  {"i8", ScalarType::kInt8, 5},
      {"s", ScalarType::kInt16, -300},         {"u16", ScalarType::kUInt16, 12345},
      {"u32", ScalarType::kUInt32, 17}};
  for (const auto& e : kExtras) {
    const ScalarField* f = c.FindField(e.name);
    ASSERT_NE(f, nullptr) << e.name;
    EXPECT_EQ(f->type(), e.type) << e.name;
    EXPECT_EQ(f->Get(1), e.value) << e.name;
  }
  EXPECT_EQ(r.report.kept_fields.size(), 9u);
}

TEST(PlyReader, ShuffledPropertiesAllTypeNamesAscii) {
  TempDir dir;
  const std::string text = std::string("ply\nformat ascii 1.0\ncomment hello\nobj_info scanner X\n") +
                           "element vertex 2\n" + kShuffledHeader + "end_header\n" +
                           "200 100.25 500000 -7 100 -2.5 -100 65000 4000000000 42 0.3333333333333333 255 1 5 0 -300 0 12345 7 17\n"
                           "200 101.25 500001 -7 100 -2.5 -100 65000 4000000000 42 0.3333333333333333 255 1 5 0 -300 0 12345 -1 17\n\n  \n";
  auto r = ReadText(dir, text);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ExpectShuffledValues(*r, 500000);
  EXPECT_EQ(r->report.format, "ply ascii 1.0");
}

TEST(PlyReader, ShuffledPropertiesLittleAndBigEndian) {
  for (bool be : {false, true}) {
    TempDir dir;
    const std::string text = std::string("ply\nformat ") + (be ? "binary_big_endian" : "binary_little_endian") +
                             " 1.0\nelement vertex 2\n" + kShuffledHeader + "end_header\n" +
                             ShuffledBinary(be, 500000.0);
    auto r = ReadText(dir, text);
    ASSERT_TRUE(r.ok()) << r.error().message;
    ExpectShuffledValues(*r, 500000.0);
  }
}

TEST(PlyReader, HeaderWithCrlfLineEnds) {
  TempDir dir;
  Bytes b;
  b.Put<float>(1).Put<float>(2).Put<float>(3);
  auto r = ReadText(dir, "ply\r\nformat binary_little_endian 1.0\r\nelement vertex 1\r\nproperty float x\r\n"
                         "property float y\r\nproperty float z\r\nend_header\r\n" + b.str());
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.positions()[0], Eigen::Vector3f(1, 2, 3));
}

// Faces before and edges after the vertices, lists included: parsed through.
TEST(PlyReader, OtherElementsBeforeAndAfterVertexBinary) {
  for (bool be : {false, true}) {
    TempDir dir;
    Bytes b(be);
    // 2 faces: list uchar int (3 and 4 indices), plus a float
    b.Put<uint8_t>(3).Put<int32_t>(0).Put<int32_t>(1).Put<int32_t>(2).Put<float>(0.5f);
    b.Put<uint8_t>(4).Put<int32_t>(0).Put<int32_t>(1).Put<int32_t>(2).Put<int32_t>(0).Put<float>(0.25f);
    // 3 vertices with a list property (skipped with a warning)
    for (int i = 0; i < 3; ++i) {
      b.Put<float>(static_cast<float>(i)).Put<uint16_t>(2).Put<double>(1.5).Put<double>(2.5);
      b.Put<float>(10.0f).Put<float>(20.0f);
    }
    // 1 edge, no lists; 1 material with an empty list
    b.Put<int32_t>(0).Put<int32_t>(1);
    b.Put<uint32_t>(0);
    const std::string header = std::string("ply\nformat ") + (be ? "binary_big_endian" : "binary_little_endian") +
                               " 1.0\n"
                               "element face 2\nproperty list uchar int vertex_indices\nproperty float q\n"
                               "element vertex 3\nproperty float x\nproperty list ushort double history\n"
                               "property float y\nproperty float z\n"
                               "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
                               "element material 1\nproperty list uint float coeffs\n"
                               "element empty 5\nend_header\n";
    auto r = ReadText(dir, header + b.str());
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->cloud.size(), 3u);
    EXPECT_EQ(r->cloud.positions()[2], Eigen::Vector3f(2, 10, 20));
    ASSERT_EQ(r->report.warnings.size(), 1u);
    EXPECT_NE(r->report.warnings[0].find("history"), std::string::npos);
  }
}

TEST(PlyReader, OtherElementsBeforeAndAfterVertexAscii) {
  TempDir dir;
  auto r = ReadText(dir,
                    "ply\nformat ascii 1.0\n"
                    "element face 2\nproperty list uchar int vertex_indices\n"
                    "element vertex 2\nproperty float x\nproperty list uchar float l\nproperty float y\nproperty float z\n"
                    "element edge 1\nproperty int a\nproperty int b\nend_header\n"
                    "3 0 1 2\n4 0 1 1 0\n"
                    "1 2 9 9 2 3\n4 0 5 6\n"
                    "0 1\n");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->cloud.size(), 2u);
  EXPECT_EQ(r->cloud.positions()[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(r->cloud.positions()[1], Eigen::Vector3f(4, 5, 6));
}

TEST(PlyReader, ChannelAliasesAndColourScales) {
  TempDir dir;
  auto r = ReadText(dir,
                    "ply\nformat ascii 1.0\nelement vertex 2\n"
                    "property float x\nproperty float y\nproperty float z\n"
                    "property float diffuse_red\nproperty float diffuse_green\nproperty float diffuse_blue\n"
                    "property float scalar_intensity\nproperty float curvature\nproperty uchar class\n"
                    "property int instance\nproperty uchar alpha\nproperty float red\nend_header\n"
                    "0 0 0 0.5 1 0 7.5 0.01 3 12 128 0.25\n"
                    "0 0 1 2 -1 nan 7.5 0.01 3 12 128 0.25\n");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.colors()[0], (Rgb16{32768, 65535, 0}));  // float 0..1 scale
  EXPECT_EQ(r->cloud.colors()[1], (Rgb16{65535, 0, 0}));       // clamped, NaN -> 0
  EXPECT_EQ(r->cloud.intensity()[0], 7.5f);
  EXPECT_EQ(r->cloud.curvature()[0], 0.01f);
  EXPECT_EQ(r->cloud.labels()[0], 3);
  EXPECT_EQ(r->cloud.object_ids()[0], 12);
  ASSERT_NE(r->cloud.FindField("alpha"), nullptr);
  EXPECT_EQ(r->cloud.FindField("alpha")->type(), ScalarType::kUInt8);
  // "red" after diffuse_red: the colour is taken, so it is kept as itself.
  ASSERT_NE(r->cloud.FindField("red"), nullptr);
  EXPECT_EQ(r->cloud.FindField("red")->Get(0), 0.25);
}

TEST(PlyReader, IncompleteNormalsStayExtraFields) {
  TempDir dir;
  auto r = ReadText(dir, "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                         "property float z\nproperty float nx\nproperty ushort red\nend_header\n1 2 3 0.5 7\n");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_FALSE(r->cloud.has_normals());
  EXPECT_FALSE(r->cloud.has_colors());
  ASSERT_NE(r->cloud.FindField("nx"), nullptr);
  ASSERT_NE(r->cloud.FindField("red"), nullptr);
}

TEST(PlyReader, CrsAndUnitsComments) {
  TempDir dir;
  auto r = ReadText(dir, "ply\nformat ascii 1.0\ncomment crs EPSG:25832\ncomment units us_survey_foot\n"
                         "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                         "end_header\n1 2 3\n");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.coordinate_system().crs, "EPSG:25832");
  EXPECT_EQ(r->cloud.coordinate_system().unit, LengthUnit::kUsSurveyFoot);
}

const std::string kXyzAscii =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "property int label\nend_header\n";

TEST(PlyReader, NonFiniteDroppedOnRequestAndCounted) {
  TempDir dir;
  ReadOptions o;
  o.non_finite = NonFinitePolicy::kDrop;
  auto r = ReadText(dir, kXyzAscii + "1 2 3 10\nnan 0 0 11\n4 inf 6 12\n", o);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->cloud.size(), 1u);
  EXPECT_EQ(r->report.non_finite_dropped, 2u);
  EXPECT_EQ(r->cloud.labels(), (std::vector<int32_t>{10}));
}

TEST(PlyReader, NonFiniteIsAnErrorByDefault) {
  ExpectError(kXyzAscii + "1 2 3 10\n4 5 6 11\nnan 0 0 11\n", ErrorCode::kInvalidData, "point 2");
  ReadOptions o;
  o.non_finite = NonFinitePolicy::kDrop;
  ExpectError(kXyzAscii + "nan 2 3 10\nnan 5 6 11\nnan 0 0 11\n", ErrorCode::kInvalidData, "no points", o);
}

TEST(PlyReader, DroppedPointsKeepChannelsAlignedAcrossBatches) {
  // 10 000 binary points, every 7th NaN: the other channels must follow the drops.
  TempDir dir;
  Bytes b;
  size_t expected = 0;
  for (int i = 0; i < 10000; ++i) {
    const bool bad = i % 7 == 3;
    b.Put<float>(bad ? NAN : static_cast<float>(i) * 0.5f).Put<float>(0).Put<float>(0).Put<int32_t>(i).Put<uint16_t>(static_cast<uint16_t>(i));
    expected += bad ? 0 : 1;
  }
  ReadOptions o;
  o.non_finite = NonFinitePolicy::kDrop;
  auto r = ReadText(dir, "ply\nformat binary_little_endian 1.0\nelement vertex 10000\nproperty float x\n"
                         "property float y\nproperty float z\nproperty int label\nproperty ushort tag\n"
                         "end_header\n" + b.str(), o);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->cloud.size(), expected);
  const ScalarField* tag = r->cloud.FindField("tag");
  for (size_t i = 0; i < r->cloud.size(); ++i) {
    ASSERT_EQ(r->cloud.labels()[i], static_cast<int32_t>(r->cloud.positions()[i].x() * 2));
    ASSERT_EQ(tag->Get(i), static_cast<double>(r->cloud.labels()[i]));
  }
}

TEST(PlyReader, CancelViaProgress) {
  TempDir dir;
  ReadOptions o;
  o.progress = Progress([](std::string_view, double) { return false; });
  auto r = ReadText(dir, kXyzAscii + "1 2 3 1\n4 5 6 1\n7 8 9 1\n", o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kCancelled);
}

TEST(PlyReader, MissingFileIsNotFound) {
  auto r = ReadPly("/nonexistent/file.ply");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kNotFound);
}

// --- broken files -----------------------------------------------------------

TEST(PlyReaderBroken, HeaderFaults) {
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  ExpectError("", ErrorCode::kInvalidData, "header");
  ExpectError("PCD\nformat ascii 1.0\n", ErrorCode::kInvalidData, "not a PLY file");
  ExpectError("ply\nelement vertex 1\n" + xyz + "end_header\n1 2 3\n", ErrorCode::kInvalidData, "format");
  ExpectError("ply\nend_header\n", ErrorCode::kInvalidData, "no 'format'");
  ExpectError("ply\nformat binary_middle_endian 1.0\n", ErrorCode::kUnsupportedFormat, "binary_middle_endian");
  ExpectError("ply\nformat ascii 2.0\n", ErrorCode::kUnsupportedFormat, "version");
  ExpectError("ply\nformat ascii 1.0\nproperty float x\n", ErrorCode::kInvalidData, "before any 'element'");
  ExpectError("ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\n", ErrorCode::kInvalidData, "float128");
  ExpectError("ply\nformat ascii 1.0\nelement vertex 1\nproperty list float int x\n", ErrorCode::kInvalidData,
              "not an integer type");
  ExpectError("ply\nformat ascii 1.0\nelement vertex x\n", ErrorCode::kInvalidData, "invalid count");
  ExpectError("ply\nformat ascii 1.0\nelement vertex -4\n", ErrorCode::kInvalidData, "invalid count");
  ExpectError("ply\nformat ascii 1.0\nelement vertex 1\n" + xyz + "property float x\n", ErrorCode::kInvalidData,
              "declared twice");
  ExpectError("ply\nformat ascii 1.0\nelement vertex 1\n" + xyz + "element vertex 1\n", ErrorCode::kInvalidData,
              "declared twice");
  ExpectError("ply\nformat ascii 1.0\nelement vertex 1\n" + xyz + "bogus line\n", ErrorCode::kInvalidData,
              "unknown header line");
  ExpectError("ply\nformat ascii 1.0\nelement vertex 1\n" + xyz, ErrorCode::kInvalidData, "end_header");
  ExpectError("ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int v\nend_header\n3 0 1 2\n",
              ErrorCode::kInvalidData, "no 'vertex' element");
  ExpectError("ply\nformat ascii 1.0\nelement vertex 0\n" + xyz + "end_header\n", ErrorCode::kInvalidData,
              "no points");
  ExpectError("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n",
              ErrorCode::kInvalidData, "no 'z' property");
}

TEST(PlyReaderBroken, HeaderWithoutEndWithinLimit) {
  ExpectError("ply\nformat ascii 1.0\n" + std::string(kMaxPlyHeaderBytes + 10, 'c'), ErrorCode::kInvalidData,
              "end_header");
}

const std::string kXyzBinaryHeader(const std::string& count) {
  return "ply\nformat binary_little_endian 1.0\nelement vertex " + count +
         "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
}

TEST(PlyReaderBroken, CountsThatLieAreCaughtBeforeAllocating) {
  // 10^15 points would need 12 PB: refused from the file size, no allocation.
  ExpectError(kXyzBinaryHeader("1000000000000000") + std::string(24, '\0'), ErrorCode::kInvalidData,
              "only 24 bytes");
  ExpectError(kXyzBinaryHeader("18446744073709551615") + std::string(24, '\0'), ErrorCode::kInvalidData,
              "only 24 bytes");
  ExpectError(kXyzBinaryHeader("3") + std::string(30, '\0'), ErrorCode::kInvalidData, "only 30 bytes");
  ExpectError(kXyzAscii + "1 2 3 4\n", ErrorCode::kInvalidData, "bytes of data follow");
  // A face element whose count lies, after valid vertices.
  ExpectError("ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
              "property float z\nelement face 99999999999\nproperty list uchar int v\nend_header\n" +
                  std::string(12, '\0') + std::string(3, '\0'),
              ErrorCode::kInvalidData, "'face' records");
}

TEST(PlyReaderBroken, BinaryListFaults) {
  const std::string head =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list char int v\nend_header\n" + std::string(12, '\0');
  Bytes negative;
  negative.Put<int8_t>(3).Put<int32_t>(0).Put<int32_t>(0).Put<int32_t>(0).Put<int8_t>(-1);
  ExpectError(head + negative.str(), ErrorCode::kInvalidData, "negative length");
  Bytes too_long;
  too_long.Put<int8_t>(100).Put<int32_t>(0).Put<int8_t>(0);
  ExpectError(head + too_long.str(), ErrorCode::kInvalidData, "more than the file holds");
  // A scalar after the list is cut short in the 2nd face.
  const std::string head2 =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list char int v\nproperty int w\nend_header\n" +
      std::string(12, '\0');
  Bytes cut;
  cut.Put<int8_t>(1).Put<int32_t>(0).Put<int32_t>(0).Put<int8_t>(0).Put<int16_t>(0);
  ExpectError(head2 + cut.str(), ErrorCode::kInvalidData, "truncated");
}

TEST(PlyReaderBroken, BinaryTrailingGarbage) {
  ExpectError(kXyzBinaryHeader("2") + std::string(24, '\0') + "junk", ErrorCode::kInvalidData,
              "4 bytes more than the header declares");
}

TEST(PlyReaderBroken, AsciiFaults) {
  ExpectError(kXyzAscii + "1 2 3 4\n5 6 7 8\n9 10 11 12\n13 14 15 16\n", ErrorCode::kInvalidData,
              "file has more data than the 3 points the header declares");
  ExpectError(kXyzAscii + "1 2 3 4\n5 6 7 8\n", ErrorCode::kInvalidData, "bytes of data follow");
  ExpectError(kXyzAscii + "1 2 3 4\n5 6 7 8\n9 10 11\n\n\n\n", ErrorCode::kInvalidData, "too few");
  ExpectError(kXyzAscii + "1 2 3 4\n5 6 7 8 9\n9 10 11 12\n", ErrorCode::kInvalidData, "has 5 values");
  ExpectError(kXyzAscii + "1 2 3 4\n5 six 7 8\n9 10 11 12\n", ErrorCode::kInvalidData, "'six' is not a float");
  ExpectError(kXyzAscii + "1 2 3 4\n5 6 7 8.5\n9 10 11 12\n", ErrorCode::kInvalidData, "'8.5' is not a int");
  ExpectError(kXyzAscii + "1 2 3 4\n5 6 7 99999999999\n9 10 11 12\n", ErrorCode::kInvalidData, "is not a int");
  ExpectError(kXyzAscii + "1 2 3 4\n5 6 7 8\n9 10 11 12 \n" + std::string(20, ' ') + "x\n",
              ErrorCode::kInvalidData, "more data");
  // Lines 4 and up of a face list are missing.
  ExpectError("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
              "element face 1\nproperty list uchar int v\nend_header\n1 2 3\n4 0 1\n",
              ErrorCode::kInvalidData, "declares 4 items");
}

TEST(PlyReaderBroken, PointFarFromTheOthersNamesItsOffset) {
  // 20 km apart: cannot share a float frame at 1 mm.
  ExpectError(kXyzAscii + "500000 4000000 0 1\n520000 4000000 0 1\n1 1 1 1\n", ErrorCode::kInvalidData,
              "16 km");
}

}  // namespace
}  // namespace asbuilt::io
