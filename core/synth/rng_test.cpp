#include "core/synth/rng.h"

#include <gtest/gtest.h>

#include <cmath>

namespace asbuilt::synth {
namespace {

TEST(Rng, SameSeedSameStreamAndKnownValues) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const double x = a.Uniform();
    EXPECT_EQ(x, b.Uniform());
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
  }
  EXPECT_NE(Rng(42).NextU64(), c.NextU64());
  // mt19937_64 is specified by the standard: its 10000th output from the
  // default seed is fixed ([rand.predef]).
  Rng d(5489u);
  uint64_t x = 0;
  for (int i = 0; i < 10000; ++i) x = d.NextU64();
  EXPECT_EQ(x, 9981545732273789042ull);
}

TEST(Rng, NormalHasUnitMomentsAndGaussianTails) {
  Rng rng(7);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  int beyond2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    sum += x;
    sum2 += x * x;
    if (std::abs(x) > 2.0) ++beyond2;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.015);
  EXPECT_NEAR(static_cast<double>(beyond2) / n, 0.0455, 0.003);  // 2-sigma tail mass
}

TEST(Rng, UniformIntAndStochasticRoundAreUnbiased) {
  Rng rng(9);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 30000; ++i) ++counts[rng.UniformInt(3)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
  double total = 0;
  for (int i = 0; i < 10000; ++i) total += static_cast<double>(rng.StochasticRound(2.3));
  EXPECT_NEAR(total / 10000, 2.3, 0.02);
  EXPECT_EQ(rng.StochasticRound(-1.0), 0u);
  EXPECT_EQ(rng.StochasticRound(std::nan("")), 0u);
  EXPECT_EQ(rng.UniformInt(0), 0u);
}

TEST(Rng, DerivedSeedsDiffer) {
  EXPECT_NE(DeriveSeed(1, 0, 0), DeriveSeed(1, 0, 1));
  EXPECT_NE(DeriveSeed(1, 0, 0), DeriveSeed(1, 1, 0));
  EXPECT_NE(DeriveSeed(1, 0, 0), DeriveSeed(2, 0, 0));
  EXPECT_EQ(DeriveSeed(1, 2, 3), DeriveSeed(1, 2, 3));
}

}  // namespace
}  // namespace asbuilt::synth
