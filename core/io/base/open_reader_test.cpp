#include "core/io/base/open_reader.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace asbuilt::io {
namespace {

TEST(OpenForReading, SmallBufferStillServesWholeFileTakes) {
  asbuilt::testing::TempDir dir;
  std::string content(100000, 'a');
  content[99999] = 'z';
  asbuilt::testing::WriteFile(dir.File("f"), content);
  auto reader = OpenForReading(dir.File("f"), {});
  ASSERT_TRUE(reader.ok());
  const uint8_t* p = (*reader)->Take(100000);  // every byte left, in one piece
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p[99999], 'z');
  EXPECT_TRUE((*reader)->at_end());
}

TEST(OpenForReading, MissingFileIsNotFound) {
  auto reader = OpenForReading("/nonexistent/x.ply", {});
  ASSERT_FALSE(reader.ok());
  EXPECT_EQ(reader.error().code, ErrorCode::kNotFound);
}

}  // namespace
}  // namespace asbuilt::io
