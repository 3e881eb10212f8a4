#include "core/io/base/output_names.h"

#include <gtest/gtest.h>

namespace asbuilt::io {
namespace {

TEST(OutputNames, BlanksReplacedAndClashesSuffixed) {
  OutputNames names;
  names.Reserve("x");
  EXPECT_EQ(names.Unique("x"), "x_2");
  EXPECT_EQ(names.Unique("x"), "x_3");
  EXPECT_EQ(names.Unique("gps time"), "gps_time");
  EXPECT_EQ(names.Unique("gps\ttime"), "gps_time_2");
  EXPECT_EQ(names.Unique(""), "field");
  EXPECT_EQ(names.Unique(""), "field_2");
}

TEST(OutputNames, OneLineRemovesLineBreaks) {
  EXPECT_EQ(OneLine("PROJCS[\"a\",\n  GEOGCS[...]]\r\n"), "PROJCS[\"a\",   GEOGCS[...]]  ");
}

}  // namespace
}  // namespace asbuilt::io
