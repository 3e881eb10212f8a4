#include "core/synth/polynomial_roots.h"

#include <gtest/gtest.h>

namespace asbuilt::synth {
namespace {

// (x - a)(x - b)(x - c)(x - d) expanded.
std::vector<double> FromRoots(std::vector<double> roots) {
  std::vector<double> c = {1.0};
  for (double r : roots) {
    std::vector<double> next(c.size() + 1, 0.0);
    for (size_t i = 0; i < c.size(); ++i) {
      next[i + 1] += c[i];
      next[i] -= r * c[i];
    }
    c = next;
  }
  return c;
}

TEST(PolynomialRoots, QuarticWithFourRealRoots) {
  const auto c = FromRoots({-1.5, 0.25, 0.3, 4.0});
  const auto roots = RealRootsInInterval(c, -10, 10);
  ASSERT_EQ(roots.size(), 4u);
  EXPECT_NEAR(roots[0], -1.5, 1e-12);
  EXPECT_NEAR(roots[1], 0.25, 1e-12);
  EXPECT_NEAR(roots[2], 0.3, 1e-12);
  EXPECT_NEAR(roots[3], 4.0, 1e-12);
}

TEST(PolynomialRoots, OnlyRootsInsideTheInterval) {
  const auto c = FromRoots({-1.5, 0.25, 0.3, 4.0});
  const auto roots = RealRootsInInterval(c, 0.0, 1.0);
  ASSERT_EQ(roots.size(), 2u);
  EXPECT_NEAR(roots[0], 0.25, 1e-12);
  EXPECT_NEAR(roots[1], 0.3, 1e-12);
}

TEST(PolynomialRoots, NoRealRoots) {
  // (x^2 + 1)(x^2 + 4)
  const double c[] = {4.0, 0.0, 5.0, 0.0, 1.0};
  EXPECT_TRUE(RealRootsInInterval(c, -100, 100).empty());
}

TEST(PolynomialRoots, DoubleRootAtACriticalPoint) {
  const auto c = FromRoots({2.0, 2.0});  // x^2 - 4x + 4
  const auto roots = RealRootsInInterval(c, 0, 5);
  ASSERT_EQ(roots.size(), 1u);
  EXPECT_DOUBLE_EQ(roots[0], 2.0);
}

TEST(PolynomialRoots, DegenerateInputs) {
  EXPECT_TRUE(RealRootsInInterval(std::vector<double>{}, 0, 1).empty());
  EXPECT_TRUE(RealRootsInInterval(std::vector<double>{3.0}, 0, 1).empty());
  const double linear_with_zero_top[] = {-1.0, 2.0, 0.0, 0.0};  // 2x - 1
  const auto r = RealRootsInInterval(linear_with_zero_top, 0, 1);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_DOUBLE_EQ(r[0], 0.5);
  EXPECT_TRUE(RealRootsInInterval(FromRoots({0.5}), 1.0, 0.0).empty());  // empty interval
}

}  // namespace
}  // namespace asbuilt::synth
