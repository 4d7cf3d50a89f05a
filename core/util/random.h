// Seeded random numbers: one generator for the synthesizers, k-means, the codebook, the initial
// pose and the benchmarks' data. std::mt19937_64 gives the same stream everywhere, but std::
// distributions differ between standard libraries, so the distributions are our own: the same
// seed gives byte-identical corpora, clusters and dances on any machine and at any thread count.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

namespace choreo::util {

// SplitMix64 of (a, b): derives independent seeds (songs, dances, instruments) from one master
// seed, so that no stream depends on how many others were drawn before it.
std::uint64_t MixSeed(std::uint64_t a, std::uint64_t b);

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  std::uint64_t Bits() { return engine_(); }
  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer in [0, n); n > 0. Rejection sampling, no modulo bias.
  std::uint64_t Below(std::uint64_t n);
  bool Chance(double p) { return Uniform() < p; }
  // Standard normal by Box-Muller (one value per call; the second is discarded for simplicity).
  double Normal();
  // Index drawn with probability proportional to weights[i] (>= 0, not all zero).
  int Weighted(const std::vector<double>& weights);

 private:
  std::mt19937_64 engine_;
};

}  // namespace choreo::util
