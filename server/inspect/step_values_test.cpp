#include "server/inspect/step_values.h"

#include <gtest/gtest.h>

namespace asbuilt::inspect {
namespace {

TEST(ParseInstance, IdKeywordAndArguments) {
  auto a = ParseInstance("#12=IFCWALL('g',#2,$)");
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->id, 12u);
  EXPECT_EQ(a->keyword, "IFCWALL");
  EXPECT_EQ(a->arguments, "'g',#2,$");
  auto b = ParseInstance("  #7 = IfcPipeSegment ( 'x' )");
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->id, 7u);
  EXPECT_EQ(b->keyword, "IFCPIPESEGMENT");
  auto complex = ParseInstance("#5=(IFCA()IFCB())");
  ASSERT_TRUE(complex.has_value());
  EXPECT_EQ(complex->keyword, "");
  EXPECT_FALSE(ParseInstance("FILE_NAME('a')").has_value());
  EXPECT_FALSE(ParseInstance("#=IFCWALL()").has_value());
  EXPECT_FALSE(ParseInstance("#3 IFCWALL()").has_value());
  EXPECT_FALSE(ParseInstance("#3=").has_value());
}

TEST(SplitParameters, HonoursStringsAndNesting) {
  const auto p = SplitParameters("'a,b', (#1,#2), $, 'it''s', 3.5");
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(p[0], "'a,b'");
  EXPECT_EQ(p[1], "(#1,#2)");
  EXPECT_EQ(p[2], "$");
  EXPECT_EQ(p[3], "'it''s'");
  EXPECT_EQ(p[4], "3.5");
  EXPECT_TRUE(SplitParameters("").empty());
}

TEST(DecodeStepString, EscapesToUtf8) {
  EXPECT_EQ(DecodeStepString("'plain'"), "plain");
  EXPECT_EQ(DecodeStepString("'it''s'"), "it's");
  EXPECT_EQ(DecodeStepString("'a\\\\b'"), "a\\b");
  EXPECT_EQ(DecodeStepString("'Gel\\X\\E4nde'"), "Gel\xC3\xA4nde");        // ä
  EXPECT_EQ(DecodeStepString("'\\S\\d'"), "\xC3\xA4");                      // 'd' + 128 = ä
  EXPECT_EQ(DecodeStepString("'\\X2\\00E400FC\\X0\\x'"), "\xC3\xA4\xC3\xBCx");  // äü
  EXPECT_EQ(DecodeStepString("'\\X4\\0001F600\\X0\\'"), "\xF0\x9F\x98\x80");
  EXPECT_EQ(DecodeStepString("'\\PA\\abc'"), "abc");
  EXPECT_EQ(DecodeStepString("''"), "");
  EXPECT_FALSE(DecodeStepString("$").has_value());
  EXPECT_FALSE(DecodeStepString("'open").has_value());
  EXPECT_EQ(DecodeStepString("'\\X2\\00E"), std::nullopt);  // no closing quote
  EXPECT_EQ(DecodeStepString("'\\X2\\00E'"), "?");           // broken run
}

TEST(ParseReference, SingleAndLists) {
  EXPECT_EQ(ParseReference("#42"), 42u);
  EXPECT_EQ(ParseReference(" #42 "), 42u);
  EXPECT_FALSE(ParseReference("#").has_value());
  EXPECT_FALSE(ParseReference("42").has_value());
  EXPECT_FALSE(ParseReference("#4x").has_value());
  EXPECT_EQ(ParseReferenceList("(#1, #22,#333)"), (std::vector<uint64_t>{1, 22, 333}));
  EXPECT_EQ(ParseReferenceList("(#1,$,*)"), (std::vector<uint64_t>{1}));
  EXPECT_TRUE(ParseReferenceList("#1").empty());
}

}  // namespace
}  // namespace asbuilt::inspect
