#include "core/io/pcd/pcd_header.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace asbuilt::io {
namespace {

using asbuilt::testing::TempDir;
using asbuilt::testing::WriteFile;

Result<PcdHeader> ParseText(const TempDir& dir, const std::string& text) {
  const std::string path = dir.File("h.pcd");
  WriteFile(path, text);
  auto reader = FileReader::Open(path);
  EXPECT_TRUE(reader.ok());
  return ReadPcdHeader(**reader);
}

TEST(PcdHeader, ParsesFieldsOffsetsAndCounts) {
  TempDir dir;
  const std::string text =
      "# .PCD v0.7 - Point Cloud Data file format\n# crs EPSG:32633\n# units metre\nVERSION 0.7\n"
      "FIELDS x y z rgb _ hist\nSIZE 4 4 8 4 1 2\nTYPE F F F U U I\nCOUNT 1 1 1 1 3 5\nWIDTH 4\nHEIGHT 2\n"
      "VIEWPOINT 1 2 3 1 0 0 0\nPOINTS 8\nDATA binary_compressed\n";
  auto h = ParseText(dir, text + "xyz");
  ASSERT_TRUE(h.ok()) << h.error().message;
  ASSERT_EQ(h->fields.size(), 6u);
  EXPECT_EQ(h->fields[2].scalar_type, ScalarType::kFloat64);
  EXPECT_EQ(h->fields[3].scalar_type, ScalarType::kUInt32);
  EXPECT_EQ(h->fields[5].scalar_type, ScalarType::kInt16);
  EXPECT_EQ(h->fields[5].offset, 4u + 4 + 8 + 4 + 3);
  EXPECT_EQ(h->point_size, 23u + 10);
  EXPECT_EQ(h->value_count(), 1u + 1 + 1 + 1 + 3 + 5);
  EXPECT_TRUE(h->organized());
  EXPECT_FALSE(h->viewpoint_is_identity());
  EXPECT_EQ(h->data, PcdData::kBinaryCompressed);
  EXPECT_EQ(h->data_offset, text.size());
  EXPECT_EQ(h->coordinate_system.crs, "EPSG:32633");
}

TEST(PcdHeader, OlderHeadersAreAcceptedLeniently) {
  TempDir dir;
  // 0.5 style: COLUMNS, no COUNT, no HEIGHT/POINTS.
  auto h = ParseText(dir, "VERSION .5\nCOLUMNS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nDATA ascii\n");
  ASSERT_TRUE(h.ok()) << h.error().message;
  EXPECT_EQ(h->points, 3u);
  EXPECT_EQ(h->height, 1u);
  // A line of other blanks (found by the fuzzer) is an empty line, not a crash.
  auto blank = ParseText(dir, "VERSION .7\n\v\f\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n");
  ASSERT_TRUE(blank.ok()) << blank.error().message;
  auto h6 = ParseText(dir, "VERSION .6\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nPOINTS 5\nDATA binary\n");
  ASSERT_TRUE(h6.ok()) << h6.error().message;
  EXPECT_EQ(h6->width, 5u);
}

TEST(PcdHeader, FormatThenParseIsTheSame) {
  PcdHeader h;
  h.fields = {{"x", 'F', 8, 1, 0, ScalarType::kFloat64}, {"label", 'U', 4, 1, 8, ScalarType::kUInt32}};
  h.width = 10;
  h.points = 10;
  h.data = PcdData::kAscii;
  h.coordinate_system.crs = "EPSG:4978";
  h.comments = {"hello"};
  h.fields.push_back({"y", 'F', 4, 1, 12, ScalarType::kFloat32});
  h.fields.push_back({"z", 'F', 4, 1, 16, ScalarType::kFloat32});
  const std::string text = FormatPcdHeader(h);
  EXPECT_EQ(text.rfind("# .PCD v0.7", 0), 0u);
  TempDir dir;
  auto back = ParseText(dir, text);
  ASSERT_TRUE(back.ok()) << back.error().message << "\n" << text;
  EXPECT_EQ(back->fields.size(), 4u);
  EXPECT_EQ(back->point_size, 20u);
  EXPECT_EQ(back->coordinate_system.crs, "EPSG:4978");
  EXPECT_TRUE(back->viewpoint_is_identity());
  EXPECT_EQ(back->data, PcdData::kAscii);
}

TEST(PcdHeader, Faults) {
  TempDir dir;
  const std::string f3 = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n";
  const struct { std::string text; std::string reason; ErrorCode code; } kCases[] = {
      {"ply\nformat ascii 1.0\n", "unknown header line", ErrorCode::kInvalidData},
      {"", "file ends inside the header", ErrorCode::kInvalidData},
      {f3 + "WIDTH 1\n", "no 'DATA' line", ErrorCode::kInvalidData},
      {f3 + "WIDTH 1\nDATA zip\n", "unsupported DATA", ErrorCode::kUnsupportedFormat},
      {"FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n", "SIZE lists 2", ErrorCode::kInvalidData},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\n", "not F, I or U", ErrorCode::kInvalidData},
      {"FIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nDATA ascii\n", "SIZE 3", ErrorCode::kInvalidData},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 0\nWIDTH 1\nDATA ascii\n", "COUNT 0", ErrorCode::kInvalidData},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 99999999\nWIDTH 1\nDATA ascii\n", "absurd", ErrorCode::kInvalidData},
      {f3 + "WIDTH 3\nHEIGHT 2\nPOINTS 5\nDATA ascii\n", "does not equal POINTS", ErrorCode::kInvalidData},
      {f3 + "WIDTH 4294967296\nHEIGHT 4294967296\nPOINTS 0\nDATA ascii\n", "does not equal", ErrorCode::kInvalidData},
      {f3 + "WIDTH -1\nDATA ascii\n", "WIDTH", ErrorCode::kInvalidData},
      {f3 + "WIDTH 1\nWIDTH 1\nDATA ascii\n", "appears twice", ErrorCode::kInvalidData},
      {f3 + "VIEWPOINT 0 0 0 1 0 0\nWIDTH 1\nDATA ascii\n", "VIEWPOINT needs 7", ErrorCode::kInvalidData},
      {f3 + "DATA ascii\n", "neither WIDTH nor POINTS", ErrorCode::kInvalidData},
      {"WIDTH 1\nDATA ascii\n", "no FIELDS", ErrorCode::kInvalidData},
  };
  for (const auto& c : kCases) {
    auto h = ParseText(dir, c.text);
    ASSERT_FALSE(h.ok()) << c.text;
    EXPECT_EQ(h.error().code, c.code) << c.text;
    EXPECT_NE(h.error().message.find(c.reason), std::string::npos) << h.error().message;
    EXPECT_NE(h.error().message.find("byte"), std::string::npos) << h.error().message;
  }
}

}  // namespace
}  // namespace asbuilt::io
