#include "core/stats/kl_divergence.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/stats/codebook.h"
#include "core/util/random.h"
#include "tests/core/stats_test_data.h"

namespace choreo::stats {
namespace {

std::vector<float> RandomPdf(int bins, std::uint64_t seed) {
  util::Random rng(seed);
  std::vector<float> p(bins);
  double total = 0;
  for (float& x : p) total += (x = float(0.05 + rng.Uniform()));
  for (float& x : p) x = float(x / total);
  return p;
}

TEST(StatsKl, Properties) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const std::vector<float> p = RandomPdf(32, seed), q = RandomPdf(32, seed + 1000);
    const double pq = KlDivergence(p.data(), q.data(), 32),
                 qp = KlDivergence(q.data(), p.data(), 32);
    EXPECT_GT(pq, 0.0);  // Gibbs' inequality, strict for p != q
    EXPECT_GT(qp, 0.0);
    const double sym = SymmetricKl(p.data(), q.data(), 32);
    EXPECT_NEAR(sym, pq + qp, 1e-9);
    EXPECT_DOUBLE_EQ(sym, SymmetricKl(q.data(), p.data(), 32));  // symmetric
    EXPECT_EQ(SymmetricKl(p.data(), p.data(), 32), 0.0);
    EXPECT_EQ(KlDivergence(p.data(), p.data(), 32), 0.0);
  }
}

TEST(StatsKl, KnownValueAndZeroBins) {
  const std::vector<float> p = {0.5f, 0.5f}, q = {0.25f, 0.75f};
  const double expected = 0.5 * std::log(0.5 / 0.25) + 0.5 * std::log(0.5 / 0.75);
  EXPECT_NEAR(KlDivergence(p.data(), q.data(), 2), expected, 1e-7);
  EXPECT_NEAR(SymmetricKl(p.data(), q.data(), 2), 0.25 * std::log(2.0) - 0.25 * std::log(2.0 / 3.0),
              1e-7);
  const std::vector<float> z = {1.0f, 0.0f};
  EXPECT_TRUE(std::isinf(SymmetricKl(p.data(), z.data(), 2)));
  EXPECT_TRUE(std::isinf(KlDivergence(p.data(), z.data(), 2)));
  EXPECT_TRUE(std::isfinite(KlDivergence(z.data(), p.data(), 2)));  // 0 ln 0 = 0
}

}  // namespace
}  // namespace choreo::stats
