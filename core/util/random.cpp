#include "core/util/random.h"

#include <cmath>

#include "core/error.h"

namespace choreo::util {

std::uint64_t MixSeed(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = a + 0x9e3779b97f4a7c15ull * (b + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

std::uint64_t Random::Below(std::uint64_t n) {
  Require(n > 0, ErrorKind::kInternal, "Random::Below needs a positive bound");
  // Accepts [0, limit), a whole multiple of n. (The synthesizers' rule: it rejects a few more
  // values than strictly needed, with probability ~n/2^64, and keeps their streams as they were.)
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t x = engine_();
  while (x >= limit) x = engine_();
  return x % n;
}

double Random::Normal() {
  const double u1 = 1.0 - Uniform();  // (0, 1]: log is finite
  const double u2 = Uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

int Random::Weighted(const std::vector<double>& weights) {
  double total = 0.0;
  for (double w : weights) total += w;
  Require(total > 0.0, ErrorKind::kInternal, "Random::Weighted needs a positive weight");
  double x = Uniform() * total;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    x -= weights[i];
    if (x < 0.0 && weights[i] > 0.0) return static_cast<int>(i);
  }
  for (std::size_t i = weights.size(); i-- > 0;) {
    if (weights[i] > 0.0) return static_cast<int>(i);
  }
  return 0;
}

}  // namespace choreo::util
