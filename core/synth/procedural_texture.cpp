#include "core/synth/procedural_texture.h"

#include <algorithm>
#include <cmath>

namespace asbuilt::synth {

namespace {

using Eigen::Vector3d;

uint64_t Mix(uint64_t z) {  // SplitMix64 finaliser
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// One finaliser over the coordinates spread by large odd constants: the
// noise evaluates 8-27 of these per call, so it must be cheap.
uint64_t HashCell(int64_t x, int64_t y, int64_t z, uint64_t seed) {
  return Mix(seed ^ (static_cast<uint64_t>(x) * 0x9e3779b97f4a7c15ULL) ^
             (static_cast<uint64_t>(y) * 0xc2b2ae3d27d4eb4fULL) ^ (static_cast<uint64_t>(z) * 0x165667b19e3779f9ULL));
}

double Unit(uint64_t h, int shift) {  // [0, 1) from 16 bits of h
  return static_cast<double>((h >> shift) & 0xffff) / 65536.0;
}

double Fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }

// Perlin's improved-noise gradient set: the 12 cube-edge directions (4
// repeated to make 16, so the top 4 bits pick one without a division).
double Gradient(uint64_t h, double x, double y, double z) {
  switch (h >> 60) {
    case 0: return x + y;
    case 1: return -x + y;
    case 2: return x - y;
    case 3: return -x - y;
    case 4: return x + z;
    case 5: return -x + z;
    case 6: return x - z;
    case 7: return -x - z;
    case 8: return y + z;
    case 9: return -y + z;
    case 10: return y - z;
    case 11: return -y - z;
    case 12: return x + y;
    case 13: return -x + y;
    case 14: return -y + z;
    default: return -y - z;
  }
}

double Lerp(double a, double b, double t) { return a + (b - a) * t; }
double Clamp01(double v) { return std::clamp(v, 0.0, 1.0); }
double SmoothStep(double a, double b, double v) {
  const double t = Clamp01((v - a) / (b - a));
  return t * t * (3.0 - 2.0 * t);
}

// Independent seeds per texture layer, so the layers do not correlate.
uint64_t Layer(uint64_t seed, uint64_t layer) { return Mix(seed + 0x632be59bd9b4e019ULL * (layer + 1)); }

// Gradient, fractal and cell noise in D = 2 or 3 dimensions (one template,
// so the ground's 2D noise is the solid noise restricted to a plane).
template <int D>
using VecD = Eigen::Matrix<double, D, 1>;

template <int D>
uint64_t HashLattice(const Eigen::Matrix<int64_t, D, 1>& cell, uint64_t seed) {
  return HashCell(cell[0], cell[1], D == 3 ? cell[D - 1] : 0, seed);
}

template <int D>
double GradientNoiseD(const VecD<D>& p, uint64_t seed) {
  const VecD<D> floor = p.array().floor().matrix();
  const Eigen::Matrix<int64_t, D, 1> base = floor.template cast<int64_t>();
  const VecD<D> f = p - floor;
  double corner[1 << D];
  for (int c = 0; c < (1 << D); ++c) {
    Eigen::Matrix<int64_t, D, 1> cell = base;
    VecD<D> d = f;
    for (int k = 0; k < D; ++k) {
      const int bit = (c >> k) & 1;
      cell[k] += bit;
      d[k] -= bit;
    }
    corner[c] = Gradient(HashLattice<D>(cell, seed), d[0], d[1], D == 3 ? d[D - 1] : 0.0);
  }
  // Multilinear blend with the quintic fade, one axis at a time.
  for (int k = 0, n = 1 << D; k < D; ++k, n >>= 1) {
    const double t = Fade(f[k]);
    for (int c = 0; c < n / 2; ++c) corner[c] = Lerp(corner[2 * c], corner[2 * c + 1], t);
  }
  return corner[0];
}

template <int D>
double FractalNoiseD(const VecD<D>& p, int octaves, double gain, uint64_t seed) {
  double sum = 0.0, norm = 0.0, amplitude = 1.0;
  VecD<D> q = p;
  const VecD<D> shift = Eigen::Vector3d(0.31, 0.57, 0.73).head<D>();
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * GradientNoiseD<D>(q, Mix(seed + static_cast<uint64_t>(o)));
    norm += amplitude;
    amplitude *= gain;
    q = 2.0 * q + shift;  // x2, offset so the octaves' lattices do not align
  }
  // Gradient noise stays mostly within +-0.7; scale the sum to about +-1.
  return norm > 0.0 ? 1.4 * sum / norm : 0.0;
}

template <int D>
CellSample CellNoiseD(const VecD<D>& p, uint64_t seed) {
  const VecD<D> floor = p.array().floor().matrix();
  const Eigen::Matrix<int64_t, D, 1> base = floor.template cast<int64_t>();
  double best = 1e9, second = 1e9;
  uint64_t best_hash = 0;
  constexpr int kNeighbours = D == 3 ? 27 : 9;
  for (int n = 0; n < kNeighbours; ++n) {
    Eigen::Matrix<int64_t, D, 1> cell = base;
    for (int k = 0, m = n; k < D; ++k, m /= 3) cell[k] += m % 3 - 1;
    const uint64_t h = HashLattice<D>(cell, seed);
    VecD<D> feature = cell.template cast<double>();
    for (int k = 0; k < D; ++k) feature[k] += Unit(h, 16 * k);
    const double d2 = (feature - p).squaredNorm();
    if (d2 < best) {
      second = best;
      best = d2;
      best_hash = h;
    } else if (d2 < second) {
      second = d2;
    }
  }
  return {std::sqrt(best), std::sqrt(second), Mix(best_hash)};
}

Vector3d Concrete(const Vector3d& base, const Vector3d& p, const Vector3d& normal, uint64_t seed) {
  // Mottling from 2 m down to 2 cm: the main source of matchable features.
  const double mottle = FractalNoise(p / 2.0, 7, 0.7, Layer(seed, 1));
  double brightness = 1.0 + 0.5 * mottle;
  // Aggregate and sand: random brightness per 1.5 cm cell.
  const CellSample grain = CellNoise(p / 0.015, Layer(seed, 2));
  brightness *= 0.9 + 0.2 * Unit(grain.cell_hash, 0);
  // Air-void pits ("bugholes"): some 6 cm cells hold a dark pit.
  const CellSample pit = CellNoise(p / 0.06, Layer(seed, 3));
  if (Unit(pit.cell_hash, 16) < 0.35) {
    const double radius = 0.12 + 0.16 * Unit(pit.cell_hash, 32);
    brightness *= 1.0 - 0.55 * (1.0 - SmoothStep(radius * 0.7, radius, pit.nearest));
  }
  // Water stains: large dark patches, and on vertical faces streaks that
  // run down (noise stretched along z).
  const double stain = FractalNoise(p / 3.0, 3, 0.5, Layer(seed, 4));
  double darken = 0.3 * SmoothStep(0.1, 0.45, stain);
  if (std::abs(normal.z()) < 0.5) {
    const Vector3d stretched(p.x() / 0.12, p.y() / 0.12, p.z() / 1.2);
    darken += 0.22 * SmoothStep(0.2, 0.6, FractalNoise(stretched, 3, 0.5, Layer(seed, 5)));
  }
  brightness *= 1.0 - std::min(darken, 0.6);
  const Vector3d tint(1.0 + 0.04 * stain, 1.0, 1.0 - 0.05 * stain);  // stains go brownish
  return (base.cwiseProduct(tint) * brightness).cwiseMax(0.0).cwiseMin(1.0);
}

Vector3d Gravel(const Vector3d& base, const Vector3d& p3, uint64_t seed) {
  const Eigen::Vector2d p = p3.head<2>();
  // Stones of 2-8 cm: one per 5 cm cell, own brightness and hue, a darker
  // matrix of fines between them.
  const CellSample stone = CellNoise2(p / 0.05, Layer(seed, 11));
  const double edge = SmoothStep(0.02, 0.12, stone.second - stone.nearest);
  const double shade = 0.55 + 0.9 * Unit(stone.cell_hash, 0);
  const Vector3d hue(0.9 + 0.2 * Unit(stone.cell_hash, 16), 1.0, 0.9 + 0.2 * Unit(stone.cell_hash, 32));
  Vector3d color = base.cwiseProduct(hue) * Lerp(0.45, shade, edge);
  // Larger variation (tyre marks, wet and dry areas) from 4 m to 8 cm.
  color *= 1.0 + 0.35 * FractalNoise2(p / 4.0, 6, 0.6, Layer(seed, 12));
  // Grass and weed patches.
  const double grass = SmoothStep(0.15, 0.4, FractalNoise2(p / 6.0, 4, 0.55, Layer(seed, 13)));
  if (grass > 0.0) {
    // Tufts of 4 cm with their own shade, in clumps of 30 cm.
    const double tufts = 0.6 + 0.8 * Unit(CellNoise2(p / 0.04, Layer(seed, 14)).cell_hash, 0);
    const double clumps = 1.0 + 0.45 * FractalNoise2(p / 0.3, 3, 0.6, Layer(seed, 15));
    const Vector3d green = Vector3d(0.05, 0.13, 0.03) * (tufts * clumps);
    color = color * (1.0 - grass) + green * grass;
  }
  return color.cwiseMax(0.0).cwiseMin(1.0);
}

Vector3d Rust(const Vector3d& base, const Vector3d& p, uint64_t seed) {
  const double n = FractalNoise(p / 0.1, 4, 0.6, Layer(seed, 21));
  return (base * (1.0 + 0.5 * n)).cwiseMax(0.0).cwiseMin(1.0);
}

Vector3d Paint(const Vector3d& base, const Vector3d& p, uint64_t seed) {
  const double n = FractalNoise(p / 0.8, 5, 0.55, Layer(seed, 31));
  return (base * (1.0 + 0.25 * n)).cwiseMax(0.0).cwiseMin(1.0);
}

}  // namespace

SurfaceLook LookForMaterial(std::string_view name) {
  if (name == "concrete" || name == "plaster") return SurfaceLook::kConcrete;
  if (name == "soil") return SurfaceLook::kGravel;
  if (name == "rebar_steel") return SurfaceLook::kRust;
  return SurfaceLook::kPaint;
}

double GradientNoise(const Vector3d& p, uint64_t seed) { return GradientNoiseD<3>(p, seed); }
double FractalNoise(const Vector3d& p, int octaves, double gain, uint64_t seed) {
  return FractalNoiseD<3>(p, octaves, gain, seed);
}
CellSample CellNoise(const Vector3d& p, uint64_t seed) { return CellNoiseD<3>(p, seed); }
double GradientNoise2(const Eigen::Vector2d& p, uint64_t seed) { return GradientNoiseD<2>(p, seed); }
double FractalNoise2(const Eigen::Vector2d& p, int octaves, double gain, uint64_t seed) {
  return FractalNoiseD<2>(p, octaves, gain, seed);
}
CellSample CellNoise2(const Eigen::Vector2d& p, uint64_t seed) { return CellNoiseD<2>(p, seed); }

Vector3d Albedo(SurfaceLook look, const Vector3d& base, const Vector3d& p, const Vector3d& normal, uint64_t seed) {
  switch (look) {
    case SurfaceLook::kConcrete: return Concrete(base, p, normal, seed);
    case SurfaceLook::kGravel: return Gravel(base, p, seed);
    case SurfaceLook::kRust: return Rust(base, p, seed);
    case SurfaceLook::kPaint: break;
  }
  return Paint(base, p, seed);
}

}  // namespace asbuilt::synth
