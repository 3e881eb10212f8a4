#include "core/bim/step21_values.h"

#include <gtest/gtest.h>

#include "core/bim/step21_text.h"

namespace asbuilt::bim {
namespace {

TEST(Step21Values, DecodesStringEscapes) {
  EXPECT_EQ(*DecodeStepString("It''s"), "It's");
  EXPECT_EQ(*DecodeStepString("a\\\\b"), "a\\b");
  EXPECT_EQ(*DecodeStepString("Gel\\X\\E4nde"), "Gel\xC3\xA4nde");
  EXPECT_EQ(*DecodeStepString("\\X2\\00E400FC\\X0\\x"), "\xC3\xA4\xC3\xBCx");
  EXPECT_EQ(*DecodeStepString("\\X2\\D83DDE00\\X0\\"), "\xF0\x9F\x98\x80");
  EXPECT_EQ(*DecodeStepString("\\X4\\0001F600\\X0\\"), "\xF0\x9F\x98\x80");
  EXPECT_EQ(*DecodeStepString("\\PA\\\\S\\d"), "\xC3\xA4");
  for (const char* bad : {"\\X2\\00E", "\\X2\\00E4", "\\X\\G1", "\\Q", "'", "\\X2\\DC00\\X0\\"})
    EXPECT_EQ(DecodeStepString(bad).error().code, ErrorCode::kInvalidData) << bad;
}

TEST(Step21Values, EncodeThenDecodeIsIdentity) {
  for (const char* text : {"plain", "quote ' and \\ backslash", "Rohr \xC3\xA4/3", "\xF0\x9F\x98\x80 emoji"}) {
    const std::string encoded = *EncodeStepString(text);
    Result<std::vector<StepValue>> v = ParseStepArguments(encoded);
    ASSERT_TRUE(v.ok()) << encoded;
    EXPECT_EQ((*v)[0].text, text);
  }
}

TEST(Step21Values, ReadsRealsAsWritten) {
  for (double x : {0.0, 1.0, -0.25, 5e-05, 500000.1234567, 4000000.000001, 1e-300, 6.123233995736766e-17}) {
    Result<std::vector<StepValue>> v = ParseStepArguments(FormatStepReal(x));
    ASSERT_TRUE(v.ok());
    EXPECT_EQ((*v)[0].kind, StepValue::Kind::kReal);
    EXPECT_EQ((*v)[0].real, x);
  }
  EXPECT_EQ((*ParseStepArguments("1.E-5"))[0].real, 1e-5);
  EXPECT_EQ((*ParseStepArguments("-7"))[0].integer, -7);
}

TEST(Step21Values, ParsesNestedAndTypedValues) {
  Result<std::vector<StepValue>> v = ParseStepArguments(" .T. , IFCLABEL('x'), ((#1,#2),()), $ ,*");
  ASSERT_TRUE(v.ok()) << v.error().message;
  ASSERT_EQ(v->size(), 5u);
  EXPECT_EQ((*v)[0].kind, StepValue::Kind::kEnum);
  EXPECT_EQ((*v)[0].text, "T");
  EXPECT_EQ((*v)[1].Text(), "x");
  EXPECT_EQ((*v)[2].items[0].items[1].Ref(), 2);
  EXPECT_TRUE((*v)[3].IsNull());
  EXPECT_EQ((*v)[4].kind, StepValue::Kind::kDerived);
  EXPECT_TRUE(ParseStepArguments("")->empty());
}

TEST(Step21Values, RejectsMalformedValuesWithOffsets) {
  for (const char* bad : {"(1,", "1,,2", "#", "#a", "'abc", ".T", "\"xyz\"", "+", "1.2.3x", "IFCLABEL", "(1 2)", "1,)",
                          "#99999999999999999999"}) {
    Result<std::vector<StepValue>> v = ParseStepArguments(bad, 100);
    ASSERT_FALSE(v.ok()) << bad;
    EXPECT_EQ(v.error().code, ErrorCode::kInvalidData);
    EXPECT_NE(v.error().message.find("at byte 1"), std::string::npos) << v.error().message;
  }
  std::string deep(200, '(');
  EXPECT_EQ(ParseStepArguments(deep).error().code, ErrorCode::kInvalidData);
}

}  // namespace
}  // namespace asbuilt::bim

namespace asbuilt::bim {
namespace {

TEST(Step21Values, SplitsTopLevelArgumentsKeepingTheirText) {
  const std::string args = "'a,''b', (1,(2,3)) ,$,\"0F\",IFCLABEL('x,y'), /* c,d */ #5";
  const std::vector<std::string_view> parts = SplitStepArguments(args);
  ASSERT_EQ(parts.size(), 6u);
  EXPECT_EQ(parts[0], "'a,''b'");
  EXPECT_EQ(parts[1], " (1,(2,3)) ");
  EXPECT_EQ(parts[2], "$");
  EXPECT_EQ(parts[4], "IFCLABEL('x,y')");
  EXPECT_EQ(parts[5], " /* c,d */ #5");
  std::string joined;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) joined += ',';
    joined += parts[i];
  }
  EXPECT_EQ(joined, args);
  EXPECT_TRUE(SplitStepArguments("  ").empty());
}

}  // namespace
}  // namespace asbuilt::bim
