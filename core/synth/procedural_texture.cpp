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

Vector3d Gravel(const Vector3d& base, const Vector3d& p, uint64_t seed) {
  // Stones of 2-8 cm: one per 5 cm cell, own brightness and hue, a darker
  // matrix of fines between them.
  const CellSample stone = CellNoise(Vector3d(p.x(), p.y(), 0.37 * p.z()) / 0.05, Layer(seed, 11));
  const double edge = SmoothStep(0.02, 0.12, stone.second - stone.nearest);
  const double shade = 0.55 + 0.9 * Unit(stone.cell_hash, 0);
  const Vector3d hue(0.9 + 0.2 * Unit(stone.cell_hash, 16), 1.0, 0.9 + 0.2 * Unit(stone.cell_hash, 32));
  Vector3d color = base.cwiseProduct(hue) * Lerp(0.45, shade, edge);
  // Larger variation (tyre marks, wet and dry areas) from 4 m to 8 cm.
  color *= 1.0 + 0.35 * FractalNoise(p / 4.0, 6, 0.6, Layer(seed, 12));
  // Grass and weed patches.
  const double grass = SmoothStep(0.15, 0.4, FractalNoise(p / 6.0, 4, 0.55, Layer(seed, 13)));
  if (grass > 0.0) {
    // Tufts of 4 cm with their own shade, in clumps of 30 cm.
    const double tufts = 0.6 + 0.8 * Unit(CellNoise(p / 0.04, Layer(seed, 14)).cell_hash, 0);
    const double clumps = 1.0 + 0.45 * FractalNoise(p / 0.3, 3, 0.6, Layer(seed, 15));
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

double GradientNoise(const Vector3d& p, uint64_t seed) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const auto ix = static_cast<int64_t>(fx), iy = static_cast<int64_t>(fy), iz = static_cast<int64_t>(fz);
  const double x = p.x() - fx, y = p.y() - fy, z = p.z() - fz;
  double corner[8];
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
    corner[c] = Gradient(HashCell(ix + dx, iy + dy, iz + dz, seed), x - dx, y - dy, z - dz);
  }
  const double u = Fade(x), v = Fade(y), w = Fade(z);
  const double x00 = Lerp(corner[0], corner[1], u), x10 = Lerp(corner[2], corner[3], u);
  const double x01 = Lerp(corner[4], corner[5], u), x11 = Lerp(corner[6], corner[7], u);
  return Lerp(Lerp(x00, x10, v), Lerp(x01, x11, v), w);
}

double FractalNoise(const Vector3d& p, int octaves, double gain, uint64_t seed) {
  double sum = 0.0, norm = 0.0, amplitude = 1.0;
  Vector3d q = p;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * GradientNoise(q, Mix(seed + static_cast<uint64_t>(o)));
    norm += amplitude;
    amplitude *= gain;
    // x2 with a small rotation-free offset so octaves' lattices do not align.
    q = 2.0 * q + Vector3d(0.31, 0.57, 0.73);
  }
  // Gradient noise stays mostly within +-0.7; scale the sum to about +-1.
  return norm > 0.0 ? 1.4 * sum / norm : 0.0;
}

CellSample CellNoise(const Vector3d& p, uint64_t seed) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const auto ix = static_cast<int64_t>(fx), iy = static_cast<int64_t>(fy), iz = static_cast<int64_t>(fz);
  double best = 1e9, second = 1e9;
  uint64_t best_hash = 0;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const uint64_t h = HashCell(ix + dx, iy + dy, iz + dz, seed);
        const Vector3d feature(fx + dx + Unit(h, 0), fy + dy + Unit(h, 16), fz + dz + Unit(h, 32));
        const double d2 = (feature - p).squaredNorm();
        if (d2 < best) {
          second = best;
          best = d2;
          best_hash = h;
        } else if (d2 < second) {
          second = d2;
        }
      }
    }
  }
  return {std::sqrt(best), std::sqrt(second), Mix(best_hash)};
}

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
