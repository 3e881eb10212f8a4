#include "core/bim/step21_text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

namespace asbuilt::bim {
namespace {

std::string Enc(std::string_view s) {
  auto r = EncodeStepString(s);
  EXPECT_TRUE(r.ok()) << s;
  return r.ok() ? *r : std::string();
}

TEST(StepString, AsciiQuotesAndBackslashes) {
  EXPECT_EQ(Enc(""), "''");
  EXPECT_EQ(Enc("P7"), "'P7'");
  EXPECT_EQ(Enc("O'Brien"), "'O''Brien'");
  EXPECT_EQ(Enc("a\\b"), "'a\\\\b'");
}

TEST(StepString, NonAsciiAsX2Utf16) {
  EXPECT_EQ(Enc("Rohr ä"), "'Rohr \\X2\\00E4\\X0\\'");
  EXPECT_EQ(Enc("Ø100mm"), "'\\X2\\00D8\\X0\\100mm'");
  EXPECT_EQ(Enc("äö"), "'\\X2\\00E400F6\\X0\\'");           // one run for neighbours
  EXPECT_EQ(Enc("管道"), "'\\X2\\7BA19053\\X0\\'");
  EXPECT_EQ(Enc("管"), "'\\X2\\7BA1\\X0\\'");
  EXPECT_EQ(Enc("😀"), "'\\X2\\D83DDE00\\X0\\'");           // surrogate pair
  EXPECT_EQ(Enc("a\nb"), "'a\\X2\\000A\\X0\\b'");           // control characters escaped too
}

TEST(StepString, RefusesInvalidUtf8NamingTheByte) {
  for (std::string_view bad : {std::string_view("ok\xff", 3), std::string_view("\xc3", 1),
                               std::string_view("a\xe2\x82", 3), std::string_view("\xc0\xaf", 2),
                               std::string_view("\xed\xa0\x80", 3)}) {
    auto r = EncodeStepString(bad);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(r.error().message.find("byte"), std::string::npos);
  }
}

TEST(StepReal, AlwaysHasADecimalPointAndUppercaseExponent) {
  EXPECT_EQ(FormatStepReal(0.0), "0.");
  EXPECT_EQ(FormatStepReal(1.0), "1.");
  EXPECT_EQ(FormatStepReal(-2.5), "-2.5");
  EXPECT_EQ(FormatStepReal(0.25), "0.25");
  EXPECT_EQ(FormatStepReal(1e-05), "1.E-05");
  EXPECT_EQ(FormatStepReal(500000.0), "500000.");
  EXPECT_EQ(FormatStepReal(4000000.1234567), "4000000.1234567");
}

TEST(StepReal, ReadsBackToTheSameDouble) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-12, 8);
  for (int i = 0; i < 20000; ++i) {
    const double v = mantissa(rng) * std::pow(10.0, exponent(rng));
    const std::string text = FormatStepReal(v);
    ASSERT_NE(text.find('.'), std::string::npos) << text;
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
  }
}

}  // namespace
}  // namespace asbuilt::bim
