#include "core/io/base/huge_pages.h"

#include <gtest/gtest.h>

#include <numeric>

namespace asbuilt::io {
namespace {

TEST(HugePages, AdviceKeepsContentsAndIgnoresSmallOrNullBuffers) {
  std::vector<uint32_t> big(3 << 20);
  std::iota(big.begin(), big.end(), 0u);
  AdviseHugePages(big);
  for (size_t i = 0; i < big.size(); i += 4099) ASSERT_EQ(big[i], i);
  std::vector<float> small(10, 1.0f);
  AdviseHugePages(small);
  EXPECT_EQ(small[9], 1.0f);
  AdviseHugePages(nullptr, size_t{1} << 30);  // nothing to advise
  std::vector<int> empty;
  AdviseHugePages(empty);
  EXPECT_TRUE(empty.empty());
}

}  // namespace
}  // namespace asbuilt::io
