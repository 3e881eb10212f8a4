#include "core/synth/procedural_texture.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/synth/rng.h"

namespace asbuilt::synth {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// Pearson correlation of two samples.
double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
  ma /= a.size();
  mb /= b.size();
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

TEST(ProceduralTexture, GradientNoiseIsZeroOnTheLatticeBoundedAndSmooth) {
  Rng rng(3);
  for (int i = 0; i < 200; ++i) {
    const Vector3d lattice(std::floor(rng.Uniform(-1e4, 1e4)), std::floor(rng.Uniform(-50, 50)), 7.0);
    EXPECT_NEAR(GradientNoise(lattice, 5), 0.0, 1e-12);
    EXPECT_NEAR(GradientNoise2(lattice.head<2>(), 5), 0.0, 1e-12);
    const Vector3d p(rng.Uniform(-100, 100), rng.Uniform(-100, 100), rng.Uniform(-100, 100));
    const double v = GradientNoise(p, 5);
    EXPECT_LE(std::abs(v), 1.5);
    // C1: a tiny step changes the value by at most ~ gradient bound x step.
    EXPECT_LT(std::abs(GradientNoise(p + Vector3d(1e-6, 0, 0), 5) - v), 1e-5);
    EXPECT_LE(std::abs(FractalNoise(p, 6, 0.6, 5)), 2.0);
  }
}

TEST(ProceduralTexture, NoiseDoesNotRepeatWithAPermutationPeriod) {
  // Ken Perlin's table repeats every 256 cells; the hashed lattice must not.
  Rng rng(4);
  std::vector<double> a, b, c;
  for (int i = 0; i < 4000; ++i) {
    const Vector3d p(rng.Uniform(0, 256), rng.Uniform(0, 256), rng.Uniform(0, 256));
    a.push_back(GradientNoise(p, 9));
    b.push_back(GradientNoise(p + Vector3d(256, 0, 0), 9));
    c.push_back(GradientNoise(p + Vector3d(0, 0, 4096), 9));
  }
  EXPECT_LT(std::abs(Correlation(a, b)), 0.1);
  EXPECT_LT(std::abs(Correlation(a, c)), 0.1);
  // A different seed is a different texture.
  std::vector<double> d;
  Rng again(4);
  for (int i = 0; i < 4000; ++i) {
    const Vector3d p(again.Uniform(0, 256), again.Uniform(0, 256), again.Uniform(0, 256));
    d.push_back(GradientNoise(p, 10));
  }
  EXPECT_LT(std::abs(Correlation(a, d)), 0.1);
}

TEST(ProceduralTexture, CellNoiseFindsTheNearestFeaturePoints) {
  Rng rng(6);
  for (int i = 0; i < 300; ++i) {
    const Vector3d p(rng.Uniform(-20, 20), rng.Uniform(-20, 20), rng.Uniform(-20, 20));
    const CellSample s = CellNoise(p, 2);
    EXPECT_GE(s.nearest, 0.0);
    EXPECT_LE(s.nearest, s.second);
    EXPECT_LE(s.nearest, std::sqrt(3.0));  // the point's own cell holds a feature point
    // Continuity: a small step moves F1 by at most the step.
    EXPECT_LE(std::abs(CellNoise(p + Vector3d(1e-4, 0, 0), 2).nearest - s.nearest), 1e-4 + 1e-12);
    const CellSample flat = CellNoise2(p.head<2>(), 2);
    EXPECT_LE(flat.nearest, flat.second);
    EXPECT_LE(flat.nearest, std::sqrt(2.0));
  }
}

TEST(ProceduralTexture, AlbedoIsDeterministicInRangeAndVaries) {
  const Vector3d base(0.4, 0.39, 0.35);
  for (const SurfaceLook look : {SurfaceLook::kConcrete, SurfaceLook::kGravel, SurfaceLook::kRust, SurfaceLook::kPaint}) {
    Rng rng(7);
    double lo = 1.0, hi = 0.0;
    for (int i = 0; i < 2000; ++i) {
      const Vector3d p(rng.Uniform(0, 10), rng.Uniform(0, 10), rng.Uniform(0, 2));
      const Vector3d a = Albedo(look, base, p, Vector3d::UnitX(), 1);
      EXPECT_EQ(a, Albedo(look, base, p, Vector3d::UnitX(), 1));
      EXPECT_TRUE((a.array() >= 0.0).all() && (a.array() <= 1.0).all());
      lo = std::min(lo, a.y());
      hi = std::max(hi, a.y());
    }
    EXPECT_GT(hi - lo, 0.08) << static_cast<int>(look);  // textured, not flat
  }
  EXPECT_EQ(LookForMaterial("concrete"), SurfaceLook::kConcrete);
  EXPECT_EQ(LookForMaterial("soil"), SurfaceLook::kGravel);
  EXPECT_EQ(LookForMaterial("rebar_steel"), SurfaceLook::kRust);
  EXPECT_EQ(LookForMaterial("painted_steel"), SurfaceLook::kPaint);
}

}  // namespace
}  // namespace asbuilt::synth
