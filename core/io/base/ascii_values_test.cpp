#include "core/io/base/ascii_values.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace asbuilt::io {
namespace {

template <typename T>
T Parse(std::string_view token, ScalarType type, bool* ok = nullptr) {
  uint8_t raw[8] = {};
  const bool parsed = ParseAsciiValue(token, type, raw);
  if (ok) *ok = parsed;
  T v;
  std::memcpy(&v, raw, sizeof(T));
  return v;
}

bool Accepts(std::string_view token, ScalarType type) {
  uint8_t raw[8];
  return ParseAsciiValue(token, type, raw);
}

TEST(AsciiValues, IntegersAtTheirLimits) {
  EXPECT_EQ(Parse<int8_t>("-128", ScalarType::kInt8), -128);
  EXPECT_EQ(Parse<uint8_t>("255", ScalarType::kUInt8), 255);
  EXPECT_EQ(Parse<uint16_t>("65535", ScalarType::kUInt16), 65535);
  EXPECT_EQ(Parse<int32_t>("-2147483648", ScalarType::kInt32), std::numeric_limits<int32_t>::min());
  EXPECT_EQ(Parse<uint32_t>("4294967295", ScalarType::kUInt32), 4294967295u);
  EXPECT_EQ(Parse<uint64_t>("18446744073709551615", ScalarType::kUInt64), UINT64_MAX);
  EXPECT_FALSE(Accepts("256", ScalarType::kUInt8));
  EXPECT_FALSE(Accepts("-1", ScalarType::kUInt16));
  EXPECT_FALSE(Accepts("2147483648", ScalarType::kInt32));
}

TEST(AsciiValues, IntegralDecimalsAcceptedOthersNot) {
  EXPECT_EQ(Parse<int32_t>("3.0", ScalarType::kInt32), 3);
  EXPECT_EQ(Parse<uint8_t>("+7", ScalarType::kUInt8), 7);
  EXPECT_EQ(Parse<int16_t>("1e3", ScalarType::kInt16), 1000);
  EXPECT_FALSE(Accepts("3.5", ScalarType::kInt32));
  EXPECT_FALSE(Accepts("nan", ScalarType::kInt32));
  EXPECT_FALSE(Accepts("1e10", ScalarType::kInt32));
  EXPECT_FALSE(Accepts("12abc", ScalarType::kInt32));
  EXPECT_FALSE(Accepts("", ScalarType::kInt32));
  EXPECT_FALSE(Accepts("+", ScalarType::kFloat32));
  EXPECT_FALSE(Accepts("+-1", ScalarType::kFloat32));
}

TEST(AsciiValues, FloatsIncludingNonFinite) {
  EXPECT_EQ(Parse<float>("0.1", ScalarType::kFloat32), 0.1f);
  EXPECT_EQ(Parse<double>("-2.5e-3", ScalarType::kFloat64), -2.5e-3);
  EXPECT_TRUE(std::isnan(Parse<float>("nan", ScalarType::kFloat32)));
  EXPECT_TRUE(std::isinf(Parse<double>("-inf", ScalarType::kFloat64)));
  EXPECT_FALSE(Accepts("1.0.0", ScalarType::kFloat64));
  EXPECT_FALSE(Accepts("1e999", ScalarType::kFloat64));  // out of range, not silently inf
}

TEST(AsciiValues, ShortestTextReadsBackBitExact) {
  const float floats[] = {0.1f, 1.0f / 3.0f, 500000.12f, -1e-38f, 3.4028235e38f, 1.17549435e-38f};
  for (float f : floats) {
    std::string text;
    AppendAsciiValue(text, ScalarType::kFloat32, reinterpret_cast<const uint8_t*>(&f));
    EXPECT_EQ(Parse<float>(text, ScalarType::kFloat32), f) << text;
  }
  const double doubles[] = {0.1, 1.0 / 3.0, 4000123.4567891234, 5e-324, 1.7976931348623157e308};
  for (double d : doubles) {
    std::string text;
    AppendAsciiValue(text, ScalarType::kFloat64, reinterpret_cast<const uint8_t*>(&d));
    EXPECT_EQ(Parse<double>(text, ScalarType::kFloat64), d) << text;
  }
  std::string text;
  const float tenth = 0.1f;
  AppendAsciiValue(text, ScalarType::kFloat32, reinterpret_cast<const uint8_t*>(&tenth));
  EXPECT_EQ(text, "0.1");  // shortest, not 0.100000001
  const int64_t big = INT64_MIN;
  text.clear();
  AppendAsciiValue(text, ScalarType::kInt64, reinterpret_cast<const uint8_t*>(&big));
  EXPECT_EQ(text, "-9223372036854775808");
}

TEST(AsciiValues, TokensAndBlanks) {
  std::vector<std::string_view> tokens;
  SplitAsciiTokens("  1\t2   3\r", tokens);
  EXPECT_EQ(tokens, (std::vector<std::string_view>{"1", "2", "3"}));
  SplitAsciiTokens(" \t ", tokens);
  EXPECT_TRUE(tokens.empty());
  EXPECT_TRUE(IsBlank(" \t\r\n"));
  EXPECT_FALSE(IsBlank(" x "));
  uint64_t v = 0;
  EXPECT_TRUE(ParseAsciiUnsigned("4294967295", v));
  EXPECT_EQ(v, 4294967295u);
  EXPECT_FALSE(ParseAsciiUnsigned("-1", v));
  EXPECT_FALSE(ParseAsciiUnsigned("1.5", v));
}

}  // namespace
}  // namespace asbuilt::io
