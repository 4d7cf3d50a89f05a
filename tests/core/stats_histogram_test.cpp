#include "core/stats/histogram.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/stats/codebook.h"

namespace choreo::stats {
namespace {

TEST(StatsHistogram, CountsAndSmoothedPdf) {
  const std::vector<std::uint16_t> labels = {0, 2, 2, 3, 2};
  std::vector<float> counts(4, 0.0f);
  AccumulateLabelCounts(labels.data(), labels.size(), 4, counts.data());
  EXPECT_EQ(counts, (std::vector<float>{1, 0, 3, 1}));
  const std::vector<float> pdf = LabelPdf(labels.data(), labels.size(), 4, 0.5);
  // (count + 0.5) / (5 + 4 * 0.5)
  EXPECT_FLOAT_EQ(pdf[0], 1.5f / 7);
  EXPECT_FLOAT_EQ(pdf[1], 0.5f / 7);
  EXPECT_FLOAT_EQ(pdf[2], 3.5f / 7);
  EXPECT_FLOAT_EQ(pdf[3], 1.5f / 7);
  const std::vector<float> raw = LabelPdf(labels.data(), labels.size(), 4, 0.0);
  EXPECT_FLOAT_EQ(raw[1], 0.0f);
  EXPECT_FLOAT_EQ(raw[2], 0.6f);
}

TEST(StatsHistogram, EmptyInputGivesUniformAndBadLabelsThrow) {
  const std::vector<float> pdf = LabelPdf(nullptr, 0, 5, 0.0);
  for (float p : pdf) EXPECT_FLOAT_EQ(p, 0.2f);
  const std::vector<std::uint16_t> labels = {1, 7};
  EXPECT_THROW(LabelPdf(labels.data(), labels.size(), 4, 1e-3), Error);
  EXPECT_THROW(LabelPdf(labels.data(), 1, 4, -1.0), Error);
}

}  // namespace
}  // namespace choreo::stats
