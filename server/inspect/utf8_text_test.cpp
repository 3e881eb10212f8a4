#include "server/inspect/utf8_text.h"

#include <gtest/gtest.h>

namespace asbuilt::inspect {
namespace {

TEST(SanitizeUtf8, KeepsValidUtf8AndReplacesTheRest) {
  EXPECT_EQ(SanitizeUtf8("plain ASCII"), "plain ASCII");
  EXPECT_EQ(SanitizeUtf8("Gel\xC3\xA4nde \xE2\x82\xAC \xF0\x9F\x98\x80"), "Gel\xC3\xA4nde \xE2\x82\xAC \xF0\x9F\x98\x80");
  EXPECT_EQ(SanitizeUtf8("Gel\xE4nde"), "Gel?nde");                // Latin-1
  EXPECT_EQ(SanitizeUtf8("\xC0\xAF"), "??");                       // overlong '/'
  EXPECT_EQ(SanitizeUtf8("\xED\xA0\x80"), "???");                  // surrogate
  EXPECT_EQ(SanitizeUtf8("\xF4\x90\x80\x80"), "????");             // above U+10FFFF
  EXPECT_EQ(SanitizeUtf8("cut \xE2\x82"), "cut ??");
  EXPECT_EQ(SanitizeUtf8(std::string("a\0b\x7F", 4)), "a?b?");
  EXPECT_EQ(SanitizeUtf8("WKT[\n\t\"x\"]\r\n"), "WKT[\n\t\"x\"]\r\n");  // line breaks kept
}

}  // namespace
}  // namespace asbuilt::inspect
