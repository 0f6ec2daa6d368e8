#pragma once
// Deterministic random numbers: SplitMix64 streams, and values keyed by (seed, a, b) so that
// a bond's strength depends on its particles' ids, not on the order bonds are made in.
#include <cmath>
#include <cstdint>
#include <numbers>

namespace rj {

inline uint64_t mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

struct Random {
  uint64_t state;
  explicit Random(uint64_t seed) : state(seed) {}
  uint64_t next() { return mix64(state += 0x9e3779b97f4a7c15ULL); }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal (Box-Muller, one value per call).
  double normal() {
    const double u1 = 1.0 - uniform(); // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
};

// A stream of its own for each (seed, a, b).
inline Random keyed_random(uint64_t seed, uint64_t a, uint64_t b) {
  return Random(mix64(seed ^ mix64(a * 0x9e3779b97f4a7c15ULL + mix64(b + 0x632be59bd9b4e019ULL))));
}

// Normal(mean, std) truncated to positive values (redrawn until positive; std = 0 gives mean).
inline double positive_normal(Random& r, double mean, double std) {
  if (std <= 0.0) return mean;
  for (int tries = 0; tries < 64; ++tries) {
    const double v = mean + std * r.normal();
    if (v > 0.0) return v;
  }
  return mean;
}

} // namespace rj
