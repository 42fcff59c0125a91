// Portable random draws for the generator. The standard distributions are implementation-defined,
// so the generator draws through these helpers, which depend only on the 64-bit Rng output: the
// same seed gives the same scenario on every standard library.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/rng.h"

namespace g2dp {

class Sampler {
 public:
  explicit Sampler(std::uint64_t seed) : rng_(seed) {}

  // u in [0, 1): the top 53 bits of one draw times 2^-53.
  double Unit() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Unit(); }
  // Integer in [lo, hi] (inclusive).
  int Int(int lo, int hi) {
    return lo + static_cast<int>(Unit() * static_cast<double>(hi - lo + 1));
  }
  bool Bernoulli(double p) { return Unit() < p; }
  // Standard normal by Box-Muller (one value per call, two draws).
  double Normal(double mean, double stddev) {
    const double u1 = 1.0 - Unit();
    const double u2 = Unit();
    return mean +
           stddev * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
  }
  // Index drawn with probability proportional to weights (all >= 0, not all 0).
  int Weighted(const std::vector<double>& weights) {
    double total = 0.0;
    for (double w : weights) total += w;
    double u = Unit() * total;
    for (size_t i = 0; i < weights.size(); ++i) {
      if (u < weights[i]) return static_cast<int>(i);
      u -= weights[i];
    }
    return static_cast<int>(weights.size()) - 1;
  }
  std::uint64_t Next() { return rng_(); }

 private:
  Rng rng_;
};

}  // namespace g2dp
