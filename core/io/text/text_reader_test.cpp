#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/io/text/text_format.h"
#include "tests/support/test_support.h"

namespace asbuilt::io {
namespace {

using asbuilt::testing::TempDir;
using asbuilt::testing::WriteFile;
using ::testing::HasSubstr;

Result<ReadResult> ReadString(const TempDir& dir, const std::string& content,
                              const ReadOptions& options = {}, const std::string& name = "cloud.xyz") {
  const std::string path = dir.File(name);
  WriteFile(path, content);
  return ReadText(path, options);
}

void ExpectError(const Result<ReadResult>& r, ErrorCode code, const std::string& name,
                 const std::string& where, const std::string& needle) {
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, code) << r.error().message;
  EXPECT_THAT(r.error().message, HasSubstr(name));
  EXPECT_THAT(r.error().message, HasSubstr(where));
  EXPECT_THAT(r.error().message, HasSubstr(needle));
}

TEST(TextReader, ReadsEachDelimiter) {
  TempDir dir;
  const std::vector<std::string> files = {
      "1.5,2.5,3.5\n4,5,6\n", "1.5;2.5;3.5\n4;5;6\n", "1.5\t2.5\t3.5\n4\t5\t6\n",
      "1.5   2.5 3.5\n  4 5\t6  \n", "1.5, 2.5, 3.5\r\n4, 5, 6\r\n"};
  for (const auto& content : files) {
    auto r = ReadString(dir, content);
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->cloud.size(), 2u) << content;
    EXPECT_EQ(r->cloud.GlobalPosition(0), Eigen::Vector3d(1.5, 2.5, 3.5));
    EXPECT_EQ(r->cloud.GlobalPosition(1), Eigen::Vector3d(4, 5, 6));
  }
}

TEST(TextReader, ColumnCountRules) {
  TempDir dir;
  auto four = ReadString(dir, "1 2 3 0.5\n");
  ASSERT_TRUE(four.ok());
  EXPECT_EQ(four->cloud.intensity(), std::vector<float>{0.5f});
  auto six = ReadString(dir, "1 2 3 255 128 0\n");
  ASSERT_TRUE(six.ok());
  EXPECT_EQ(six->cloud.colors()[0], (Rgb16{65535, 128 * 257, 0}));
  auto seven = ReadString(dir, "1 2 3 -1200 10 20 30\n");
  ASSERT_TRUE(seven.ok());
  EXPECT_EQ(seven->cloud.intensity()[0], -1200.0f);
  EXPECT_EQ(seven->cloud.colors()[0], (Rgb16{10 * 257, 20 * 257, 30 * 257}));
  auto nine = ReadString(dir, "1 2 3 1 2 3 0 0.6 0.8\n");
  ASSERT_TRUE(nine.ok());
  EXPECT_EQ(nine->cloud.normals()[0], Eigen::Vector3f(0, 0.6f, 0.8f));
  EXPECT_EQ(nine->cloud.colors()[0], (Rgb16{257, 514, 771}));
  ExpectError(ReadString(dir, "# c\n1 2 3 4 5\n"), ErrorCode::kInvalidArgument, "cloud.xyz",
              "line 2", "give a column mapping");
  // Normals where the rule expects colours: the message says what to do.
  ExpectError(ReadString(dir, "1 2 3 0.57 0.57 0.57\n"), ErrorCode::kInvalidData, "cloud.xyz",
              "byte 6", "column mapping");
}

TEST(TextReader, SixteenBitColoursAreKeptAsStored) {
  TempDir dir;
  auto r = ReadString(dir, "1 2 3 300 2 65535\n1 2 3 0 0 1\n");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->cloud.colors()[0], (Rgb16{300, 2, 65535}));
  EXPECT_EQ(r->cloud.colors()[1], (Rgb16{0, 0, 1}));
}

TEST(TextReader, HeaderLineGivesTheMapping) {
  TempDir dir;
  auto r = ReadString(dir,
                      "X,Y,Z,Nx,Ny,Nz,R,G,B,Intensity,Scalar field,Classification\n"
                      "500000.001,4000000.002,12.5,0,0,1,255,0,10,7,-0.25,6\n",
                      {}, "cloud.csv");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const PointCloud& c = r->cloud;
  EXPECT_NEAR(c.GlobalPosition(0).x(), 500000.001, 5e-4);
  EXPECT_NEAR(c.GlobalPosition(0).y(), 4000000.002, 5e-4);
  EXPECT_EQ(c.normals()[0], Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(c.colors()[0], (Rgb16{65535, 0, 2570}));
  EXPECT_EQ(c.intensity()[0], 7.0f);
  EXPECT_EQ(c.labels()[0], 6);
  ASSERT_NE(c.FindField("Scalar field"), nullptr);
  EXPECT_EQ(c.FindField("Scalar field")->Get(0), -0.25);
  EXPECT_EQ(r->report.kept_fields, std::vector<std::string>{"Scalar field"});
  EXPECT_THAT(r->report.format, HasSubstr("comma"));
}

TEST(TextReader, CloudCompareHeaderCommentGivesTheMapping) {
  TempDir dir;
  auto r = ReadString(dir, "//X,Y,Z,Nx,Ny,Nz\n1,2,3,1,0,0\n");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.normals()[0], Eigen::Vector3f(1, 0, 0));
  EXPECT_FALSE(r->cloud.has_colors());
}

TEST(TextReader, OrdinaryCommentsAreNotHeaders) {
  TempDir dir;
  auto r = ReadString(dir, "# my scan data\n1 2 3\n");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.GlobalPosition(0), Eigen::Vector3d(1, 2, 3));
}

TEST(TextReader, TabsAndBlanksMixed) {
  TempDir dir;
  auto mixed = ReadString(dir, "1 2\t3\n4\t5 6\n");
  ASSERT_TRUE(mixed.ok()) << mixed.error().message;
  EXPECT_EQ(mixed->cloud.GlobalPosition(1), Eigen::Vector3d(4, 5, 6));
  auto header = ReadString(dir, "X\tY\tZ\tScalar field\n1\t2\t3\t0.5\n");
  ASSERT_TRUE(header.ok()) << header.error().message;
  ASSERT_NE(header->cloud.FindField("Scalar field"), nullptr);
  EXPECT_EQ(header->cloud.FindField("Scalar field")->Get(0), 0.5);
}

TEST(TextReader, ExplicitMappingSkipsAndAddsFields) {
  TempDir dir;
  ReadOptions options;
  options.text.columns = "x,y,z,_,nx,ny,nz,deviation";
  auto r = ReadString(dir, "1 2 3 99 0 1 0 0.125\n4 5 6 99 1 0 0 -3\n", options);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.normals()[1], Eigen::Vector3f(1, 0, 0));
  ASSERT_NE(r->cloud.FindField("deviation"), nullptr);
  EXPECT_EQ(r->cloud.FindField("deviation")->type(), ScalarType::kFloat64);
  EXPECT_EQ(r->cloud.FindField("deviation")->Get(1), -3);
  // With a mapping, a header line is skipped rather than read.
  auto h = ReadString(dir, "a b c d e f g h\n1 2 3 99 0 1 0 0.125\n", options);
  ASSERT_TRUE(h.ok()) << h.error().message;
  EXPECT_EQ(h->cloud.size(), 1u);
  options.text.columns = "x,y,nx,ny,nz";
  ExpectError(ReadString(dir, "1 2 3 4 5\n", options), ErrorCode::kInvalidArgument, "cloud.xyz",
              "byte 0", "must name column z");
}

TEST(TextReader, ExplicitDelimiterAndSkipLines) {
  TempDir dir;
  ReadOptions options;
  options.text.delimiter = '|';
  options.text.skip_lines = 2;
  auto r = ReadString(dir, "junk line one\n7 8 9 header-ish\n1|2|3\n", options);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.GlobalPosition(0), Eigen::Vector3d(1, 2, 3));
}

TEST(TextReader, PtsCountsAreChecked) {
  TempDir dir;
  auto r = ReadString(dir, "2\n1 2 3 -100 10 20 30\n4 5 6 200 40 50 60\n", {}, "scan.pts");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.size(), 2u);
  EXPECT_EQ(r->report.declared_points, 2u);
  EXPECT_THAT(r->report.format, HasSubstr("pts"));
  EXPECT_EQ(r->cloud.intensity()[0], -100.0f);
  // Two blocks, as Leica Cyclone writes several scans into one file.
  auto two = ReadString(dir, "1\n1 2 3 5\n2\n4 5 6 6\n7 8 9 7\n", {}, "scan.pts");
  ASSERT_TRUE(two.ok()) << two.error().message;
  EXPECT_EQ(two->cloud.size(), 3u);
  ExpectError(ReadString(dir, "3\n1 2 3 5\n4 5 6 6\n", {}, "scan.pts"), ErrorCode::kInvalidData,
              "scan.pts", "byte 0", "PTS point count 3 does not match the 2 points");
  ExpectError(ReadString(dir, "1\n1 2 3 5\n4 5 6 6\n", {}, "scan.pts"), ErrorCode::kInvalidData,
              "scan.pts", "line 1", "does not match the 2");
}

TEST(TextReader, BrokenLinesNameTheLineAndByte) {
  TempDir dir;
  // Line 3 starts at byte 12; its second field at byte 14.
  ExpectError(ReadString(dir, "1 2 3\n4 5 6\n7 x 9\n"), ErrorCode::kInvalidData, "cloud.xyz",
              "byte 14: line 3", "column 2 (\"x\") is not a number");
  ExpectError(ReadString(dir, "1 2 3\n4 5 6\n7 8\n"), ErrorCode::kInvalidData, "cloud.xyz",
              "byte 12: line 3", "2 columns where the column count gives 3");
  ExpectError(ReadString(dir, "1,2,3\n4,5,6,7\n"), ErrorCode::kInvalidData, "cloud.xyz",
              "byte 6: line 2", "4 columns");
  ExpectError(ReadString(dir, "x,y,z,label\n1,2,3,1.5\n"), ErrorCode::kInvalidData, "cloud.xyz",
              "line 2", "not a 32-bit integer label");
}

TEST(TextReader, NonFiniteCoordinatesFollowThePolicy) {
  TempDir dir;
  const std::string content = "1 2 3\nnan 5 6\n7 8 inf\n10 11 12\n";
  ExpectError(ReadString(dir, content), ErrorCode::kInvalidData, "cloud.xyz", "byte 6: line 2",
              "not a finite coordinate");
  ReadOptions drop;
  drop.non_finite = NonFinitePolicy::kDrop;
  auto r = ReadString(dir, content, drop);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->cloud.size(), 2u);
  EXPECT_EQ(r->report.non_finite_dropped, 2u);
  EXPECT_EQ(r->cloud.GlobalPosition(1), Eigen::Vector3d(10, 11, 12));
  ExpectError(ReadString(dir, "nan 1 2\n", drop), ErrorCode::kInvalidData, "cloud.xyz", "byte",
              "every point had a non-finite coordinate");
}

TEST(TextReader, EmptyAndCommentOnlyFilesHaveNoPoints) {
  TempDir dir;
  ExpectError(ReadString(dir, ""), ErrorCode::kInvalidData, "cloud.xyz", "byte 0", "no points");
  ExpectError(ReadString(dir, "# only\n// comments\n\n"), ErrorCode::kInvalidData, "cloud.xyz",
              "byte", "no points");
  ExpectError(ReadString(dir, "x y z\n"), ErrorCode::kInvalidData, "cloud.xyz", "byte", "no points");
}

TEST(TextReader, GeoreferencedCoordinatesKeepMillimetres) {
  TempDir dir;
  std::string content;
  for (int i = 0; i < 100; ++i) {
    content += std::to_string(500000.0 + i * 12.3456) + " " + std::to_string(4000000.0 - i * 7.891) +
               " " + std::to_string(100.0 + i * 0.001) + "\n";
  }
  auto r = ReadString(dir, content);
  ASSERT_TRUE(r.ok()) << r.error().message;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d expected(500000.0 + i * 12.3456, 4000000.0 - i * 7.891, 100.0 + i * 0.001);
    // std::to_string keeps 6 decimals: compare with 1e-6 + float rounding.
    EXPECT_LT((r->cloud.GlobalPosition(i) - expected).cwiseAbs().maxCoeff(), 1e-4) << i;
  }
}

TEST(TextReader, CancellationAndMissingFiles) {
  TempDir dir;
  ReadOptions options;
  options.progress = Progress([](std::string_view, double) { return false; });
  auto r = ReadString(dir, "1 2 3\n", options);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kCancelled);
  auto missing = ReadText(dir.File("none.xyz"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
}

}  // namespace
}  // namespace asbuilt::io
