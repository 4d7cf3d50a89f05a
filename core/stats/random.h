// Seeded random numbers with our own distribution code: std:: distributions differ between
// standard library versions, and every choreo result must be reproducible from its seed.
#pragma once

#include <cstdint>
#include <random>

namespace choreo::stats {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform integer in [0, n), n > 0, unbiased: rejects the 2^64 mod n lowest values so that
  // the accepted range is a whole multiple of n.
  std::uint64_t Below(std::uint64_t n) {
    const std::uint64_t threshold = (std::uint64_t{0} - n) % n;
    std::uint64_t r = engine_();
    while (r < threshold) r = engine_();
    return r % n;
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace choreo::stats
