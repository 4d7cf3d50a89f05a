// Test data for the core/stats tests: seeded Gaussian rows and a helper to run code under a
// given number of TBB threads.
#pragma once

#include <tbb/task_arena.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/util/random.h"

namespace choreo::stats::testdata {

// Standard normal deviates by Box-Muller from our seeded generator.
inline std::vector<double> Gaussian(std::size_t count, std::uint64_t seed) {
  util::Random rng(seed);
  std::vector<double> out(count);
  for (std::size_t i = 0; i < count; i += 2) {
    const double u = 1.0 - rng.Uniform(), v = rng.Uniform();
    const double r = std::sqrt(-2.0 * std::log(u));
    out[i] = r * std::cos(2 * M_PI * v);
    if (i + 1 < count) out[i + 1] = r * std::sin(2 * M_PI * v);
  }
  return out;
}

// `count` rows of `dim` floats around `centres` (clusters x dim), spread `sigma`, row i from
// centre i % clusters.
inline std::vector<float> Blobs(std::size_t count, int dim, const std::vector<double>& centres,
                                double sigma, std::uint64_t seed) {
  const std::size_t clusters = centres.size() / std::size_t(dim);
  const std::vector<double> noise = Gaussian(count * std::size_t(dim), seed);
  std::vector<float> rows(count * std::size_t(dim));
  for (std::size_t r = 0; r < count; ++r) {
    for (int d = 0; d < dim; ++d) {
      const std::size_t i = r * std::size_t(dim) + std::size_t(d);
      rows[i] =
          float(centres[(r % clusters) * std::size_t(dim) + std::size_t(d)] + sigma * noise[i]);
    }
  }
  return rows;
}

template <typename F>
auto WithThreads(int threads, F f) {
  tbb::task_arena arena(threads);
  return arena.execute(f);
}

}  // namespace choreo::stats::testdata
