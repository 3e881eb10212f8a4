// A seeded random generator whose output is the same on every platform.
//
// std::mt19937_64 is fully specified by the standard, but the std::
// distributions are not (std::normal_distribution differs between
// libstdc++ and libc++), so the distributions here are our own: uniform
// from the top 53 bits, normal by Box-Muller. A scene or scan is therefore a
// pure function of its seed (up to the last-bit behaviour of std::log/cos).
#pragma once

#include <cstdint>
#include <random>

namespace asbuilt::synth {

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}

  uint64_t NextU64() { return engine_(); }
  // Uniform in [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer in [0, n); n > 0. Rejection keeps it unbiased.
  uint64_t UniformInt(uint64_t n);
  // Standard normal by Box-Muller (the second value is kept for the next call).
  double Normal();
  double Normal(double mean, double sigma) { return mean + sigma * Normal(); }
  // floor(x) plus one with probability frac(x): an unbiased integer count.
  uint64_t StochasticRound(double x);

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// A seed for an independent stream (per station, per column...), mixed with
// SplitMix64 so nearby inputs give unrelated streams.
uint64_t DeriveSeed(uint64_t seed, uint64_t stream_a, uint64_t stream_b = 0);

}  // namespace asbuilt::synth
