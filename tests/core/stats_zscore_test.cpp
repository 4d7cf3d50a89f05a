#include "core/stats/zscore.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/core/stats_test_data.h"

namespace choreo::stats {
namespace {

TEST(StatsZScore, MatchesDirectMeanAndPopulationDeviation) {
  const int dim = 3;
  const std::size_t count = 10000;  // several blocks
  const std::vector<double> g = testdata::Gaussian(count * dim, 1);
  std::vector<float> rows(count * dim);
  for (std::size_t r = 0; r < count; ++r) {
    rows[r * dim + 0] = float(5.0 + 2.0 * g[r * dim + 0]);
    rows[r * dim + 1] = float(-100.0 + 0.01 * g[r * dim + 1]);
    rows[r * dim + 2] = 7.25f;  // constant
  }
  const ZScore z = FitZScore(rows.data(), count, dim);
  for (int c = 0; c < 2; ++c) {
    double mean = 0, square = 0;
    for (std::size_t r = 0; r < count; ++r) mean += rows[r * dim + c];
    mean /= count;
    for (std::size_t r = 0; r < count; ++r) square += std::pow(rows[r * dim + c] - mean, 2);
    EXPECT_NEAR(z.mean[c], mean, 1e-9 * (1 + std::abs(mean)));
    EXPECT_NEAR(z.scale[c], 1.0 / std::sqrt(square / count), 1e-6 / std::sqrt(square / count));
  }
  EXPECT_DOUBLE_EQ(z.mean[2], 7.25);
  EXPECT_EQ(z.scale[2], 0.0) << "a constant column must map to 0, not to noise";

  const std::vector<float> mean(z.mean.begin(), z.mean.end()),
      scale(z.scale.begin(), z.scale.end());
  std::vector<float> out(rows.size());
  ApplyZScore(mean.data(), scale.data(), dim, rows.data(), count, out.data());
  double m0 = 0, s0 = 0;
  for (std::size_t r = 0; r < count; ++r) m0 += out[r * dim], s0 += out[r * dim] * out[r * dim];
  EXPECT_NEAR(m0 / count, 0.0, 1e-5);
  EXPECT_NEAR(s0 / count, 1.0, 1e-4);
  for (std::size_t r = 0; r < count; ++r) ASSERT_EQ(out[r * dim + 2], 0.0f);
}

TEST(StatsZScore, BitIdenticalAtAnyThreadCount) {
  const std::vector<double> g = testdata::Gaussian(50000 * 4, 2);
  const std::vector<float> rows(g.begin(), g.end());
  const ZScore one = testdata::WithThreads(1, [&] { return FitZScore(rows.data(), 50000, 4); });
  const ZScore three = testdata::WithThreads(3, [&] { return FitZScore(rows.data(), 50000, 4); });
  EXPECT_EQ(one.mean, three.mean);
  EXPECT_EQ(one.scale, three.scale);
}

TEST(StatsZScore, RejectsEmptyInput) {
  EXPECT_THROW(FitZScore(nullptr, 0, 3), Error);
}

}  // namespace
}  // namespace choreo::stats
