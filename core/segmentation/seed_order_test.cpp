#include "core/segmentation/seed_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>

namespace asbuilt {
namespace {

TEST(SeedOrder, AscendingCurvatureTiesByIndex) {
  std::mt19937 gen(3);
  std::vector<float> c(20000);
  // Few distinct values so that ties are everywhere; one slightly negative
  // (PCA rounding) and -0.
  for (auto& v : c) v = static_cast<float>(gen() % 50) * 0.001f;
  c[17] = -1e-9f;
  c[18] = -0.0f;
  const std::vector<uint32_t> order = SeedOrder(c);
  std::vector<uint32_t> want(c.size());
  std::iota(want.begin(), want.end(), 0u);
  std::stable_sort(want.begin(), want.end(), [&](uint32_t a, uint32_t b) { return c[a] < c[b]; });
  // -0 and +0 compare equal as floats; the radix order puts -0 first, which
  // the stable sort does only when -0 comes first by index.
  ASSERT_EQ(order.size(), want.size());
  EXPECT_EQ(order[0], 17u);
  for (size_t i = 1; i < order.size(); ++i) {
    EXPECT_LE(c[order[i - 1]], c[order[i]]);
    if (c[order[i - 1]] == c[order[i]] && !std::signbit(c[order[i - 1]]) && !std::signbit(c[order[i]])) {
      EXPECT_LT(order[i - 1], order[i]);
    }
  }
}

TEST(SeedOrder, SkipsNonFiniteAndUnusablePoints) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> c = {0.3f, nan, 0.1f, inf, 0.2f, 0.1f};
  EXPECT_EQ(SeedOrder(c), (std::vector<uint32_t>{2, 5, 4, 0}));
  const std::vector<uint8_t> usable = {1, 1, 1, 1, 0, 1};
  EXPECT_EQ(SeedOrder(c, usable), (std::vector<uint32_t>{2, 5, 0}));
  EXPECT_TRUE(SeedOrder({}).empty());
}

}  // namespace
}  // namespace asbuilt
