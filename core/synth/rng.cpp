#include "core/synth/rng.h"

#include <cmath>
#include <numbers>

namespace asbuilt::synth {

uint64_t Rng::UniformInt(uint64_t n) {
  if (n <= 1) return 0;
  // Largest multiple of n that fits: values above it would bias the modulo.
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  uint64_t x = engine_();
  while (x >= limit) x = engine_();
  return x % n;
}

double Rng::Normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // 1 - U is in (0, 1]: the log never sees zero.
  const double u1 = 1.0 - Uniform();
  const double u2 = Uniform();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

uint64_t Rng::StochasticRound(double x) {
  if (!(x > 0.0)) return 0;
  const double whole = std::floor(x);
  return static_cast<uint64_t>(whole) + (Uniform() < x - whole ? 1 : 0);
}

namespace {
uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
}  // namespace

uint64_t DeriveSeed(uint64_t seed, uint64_t stream_a, uint64_t stream_b) {
  return SplitMix64(SplitMix64(SplitMix64(seed) ^ stream_a) ^ stream_b);
}

}  // namespace asbuilt::synth
