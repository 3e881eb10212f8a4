#include "core/io/text/text_tokenizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace asbuilt::io::text {
namespace {

std::vector<std::string> Split(std::string_view line, char d) {
  std::vector<std::string_view> f;
  SplitFields(line, d, f);
  return {f.begin(), f.end()};
}

TEST(TextTokenizer, DetectsTheDelimiter) {
  EXPECT_EQ(DetectDelimiter("1,2,3"), ',');
  EXPECT_EQ(DetectDelimiter("1;2;3"), ';');
  EXPECT_EQ(DetectDelimiter("1,5;2,5;3,5"), ';');
  EXPECT_EQ(DetectDelimiter("1\t2\t3"), '\t');
  EXPECT_EQ(DetectDelimiter("1  2 3"), kBlank);
  EXPECT_EQ(DetectDelimiter("  1 2 3\t"), kBlank);
}

TEST(TextTokenizer, SplitsAndTrimsFields) {
  using V = std::vector<std::string>;
  EXPECT_EQ(Split("1, 2 ,3", ','), (V{"1", "2", "3"}));
  EXPECT_EQ(Split("1,2,3,", ','), (V{"1", "2", "3"}));
  EXPECT_EQ(Split("1,,3", ','), (V{"1", "", "3"}));
  EXPECT_EQ(Split("  1   2\t3  ", kBlank), (V{"1", "2", "3"}));
  EXPECT_EQ(Split("a\tb c\td", '\t'), (V{"a", "b c", "d"}));
  EXPECT_EQ(Split("1;2;3\r", ';'), (V{"1", "2", "3"}));
  EXPECT_TRUE(Split("   ", kBlank).empty());
}

TEST(TextTokenizer, ParsesNumbersLikeStrtodWithoutLocale) {
  double v = 0;
  EXPECT_TRUE(ParseNumber("500000.123", v));
  EXPECT_EQ(v, 500000.123);
  EXPECT_TRUE(ParseNumber("+1.5", v));
  EXPECT_EQ(v, 1.5);
  EXPECT_TRUE(ParseNumber("-2.5e3", v));
  EXPECT_EQ(v, -2500);
  EXPECT_TRUE(ParseNumber("1E-3", v));
  EXPECT_EQ(v, 0.001);
  EXPECT_TRUE(ParseNumber("nan", v));
  EXPECT_TRUE(std::isnan(v));
  EXPECT_TRUE(ParseNumber("-inf", v));
  EXPECT_TRUE(std::isinf(v));
  EXPECT_FALSE(ParseNumber("", v));
  EXPECT_FALSE(ParseNumber("+", v));
  EXPECT_FALSE(ParseNumber("+-1", v));
  EXPECT_FALSE(ParseNumber("1,5", v));
  EXPECT_FALSE(ParseNumber("12abc", v));
  EXPECT_FALSE(ParseNumber("x", v));
  EXPECT_FALSE(ParseNumber("0x10", v));
}

TEST(TextTokenizer, CommentsAndBlankLines) {
  EXPECT_TRUE(IsSkippableLine(""));
  EXPECT_TRUE(IsSkippableLine("  \t"));
  EXPECT_TRUE(IsSkippableLine("# comment"));
  EXPECT_TRUE(IsSkippableLine("  //X,Y,Z"));
  EXPECT_FALSE(IsSkippableLine("1 2 3"));
  EXPECT_EQ(CommentBody("//X,Y,Z"), "X,Y,Z");
  EXPECT_EQ(CommentBody("#  x y z "), "x y z");
}

}  // namespace
}  // namespace asbuilt::io::text
