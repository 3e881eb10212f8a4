#include "core/common/progress.h"

#include <gtest/gtest.h>

#include <vector>

namespace asbuilt {
namespace {

TEST(Progress, DefaultNeverCancels) {
  Progress p;
  EXPECT_TRUE(p.Update("x", 0.5));
  EXPECT_FALSE(p.cancelled());
}

TEST(Progress, CancelIsSticky) {
  int calls = 0;
  Progress p([&](std::string_view, double) { return ++calls < 2; }, std::chrono::milliseconds(0));
  EXPECT_TRUE(p.Update("a", 0.1));
  EXPECT_FALSE(p.Update("a", 0.2));
  EXPECT_TRUE(p.cancelled());
  EXPECT_FALSE(p.Update("a", 0.3));
  EXPECT_EQ(calls, 2);
}

TEST(Progress, SubMapsRangeAndThrottles) {
  std::vector<double> seen;
  Progress p([&](std::string_view, double f) { seen.push_back(f); return true; },
             std::chrono::hours(1));
  Progress sub = p.Sub(0.5, 1.0);
  sub.Update("s", 0.0);   // first call always delivered
  sub.Update("s", 0.5);   // throttled
  sub.Update("s", 1.0);   // completion always delivered
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_DOUBLE_EQ(seen[0], 0.5);
  EXPECT_DOUBLE_EQ(seen[1], 1.0);
}

}  // namespace
}  // namespace asbuilt
