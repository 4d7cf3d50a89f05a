#include "core/stats/codebook.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "core/error.h"
#include "tests/core/stats_test_data.h"

namespace choreo::stats {
namespace {

constexpr int kDim = 34;

// Music-like frames: a few "styles" (blobs) in 34 dimensions with very different column scales,
// and one constant column like an all-zero peak column.
std::vector<float> Frames(std::size_t count, std::uint64_t seed) {
  std::vector<double> centres = testdata::Gaussian(6 * kDim, seed + 1);
  for (std::size_t i = 0; i < centres.size(); ++i) centres[i] *= 1.0 + double(i % kDim) * 10.0;
  std::vector<float> frames = testdata::Blobs(count, kDim, centres, 2.0, seed);
  for (std::size_t r = 0; r < count; ++r) frames[r * kDim + 33] = 0.0f;
  return frames;
}

bool SameCodebook(const Codebook& a, const Codebook& b) {
  const auto same = [](const std::vector<float>& x, const std::vector<float>& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * 4) == 0;
  };
  return a.feature_dim == b.feature_dim && a.pca_dim == b.pca_dim && a.clusters == b.clusters &&
         same(a.feature_mean, b.feature_mean) && same(a.feature_scale, b.feature_scale) &&
         same(a.components, b.components) && same(a.centroids, b.centroids);
}

TEST(StatsCodebook, FitIsDeterministicAtAnyThreadCount) {
  const std::size_t count = 20000;  // five blocks
  const std::vector<float> frames = Frames(count, 1);
  CodebookSettings settings;
  settings.seed = 9;
  settings.max_iterations = 25;
  const auto fit = [&] { return FitCodebook(frames.data(), count, kDim, settings); };
  const Codebook one = testdata::WithThreads(1, fit);
  const Codebook two = testdata::WithThreads(2, fit);
  const Codebook four = testdata::WithThreads(4, fit);
  EXPECT_EQ(one.pca_dim, 16);
  EXPECT_EQ(one.clusters, 32);
  EXPECT_TRUE(SameCodebook(one, two));
  EXPECT_TRUE(SameCodebook(one, four));
  EXPECT_EQ(one.feature_scale[33], 0.0f);
}

TEST(StatsCodebook, LabelsMatchABruteForcePipeline) {
  const std::size_t count = 8000;
  const std::vector<float> frames = Frames(count, 2);
  CodebookSettings settings;
  settings.pca_dim = 8;
  settings.clusters = 12;
  CodebookFitReport report;
  const Codebook codebook = FitCodebook(frames.data(), count, kDim, settings, &report);
  EXPECT_EQ(report.frames_used, count);
  EXPECT_GE(report.iterations, 1);
  std::vector<std::uint16_t> labels(count);
  LabelFrames(codebook, frames.data(), count, labels.data());
  std::size_t agree = 0;
  std::vector<int> used(settings.clusters, 0);
  for (std::size_t r = 0; r < count; ++r) {
    double y[8] = {};
    for (int k = 0; k < 8; ++k) {
      for (int c = 0; c < kDim; ++c) {
        const double z =
            (double(frames[r * kDim + c]) - codebook.feature_mean[c]) * codebook.feature_scale[c];
        y[k] += codebook.components[k * kDim + c] * z;
      }
    }
    int best = 0;
    double best_d = std::numeric_limits<double>::infinity(), mine = 0;
    for (int k = 0; k < settings.clusters; ++k) {
      double d = 0;
      for (int j = 0; j < 8; ++j) d += std::pow(y[j] - codebook.centroids[k * 8 + j], 2);
      if (d < best_d) best_d = d, best = k;
      if (k == labels[r]) mine = d;
    }
    ASSERT_LE(mine, best_d + 1e-4 * (1 + best_d)) << "frame " << r;
    agree += best == labels[r];
    ++used[labels[r]];
  }
  EXPECT_GE(agree, count - 4);
  for (int k = 0; k < settings.clusters; ++k) EXPECT_GT(used[k], 0) << "cluster " << k << " unused";
}

TEST(StatsCodebook, SampleLimitFitsOnASeededSample) {
  const std::size_t count = 20000;
  const std::vector<float> frames = Frames(count, 3);
  CodebookSettings settings;
  settings.sample_limit = 5000;
  CodebookFitReport report;
  const Codebook a = FitCodebook(frames.data(), count, kDim, settings, &report);
  EXPECT_EQ(report.frames_used, 5000u);
  const Codebook b =
      testdata::WithThreads(1, [&] { return FitCodebook(frames.data(), count, kDim, settings); });
  EXPECT_TRUE(SameCodebook(a, b));
  settings.sample_limit = 0;
  const Codebook all = FitCodebook(frames.data(), count, kDim, settings);
  EXPECT_FALSE(SameCodebook(a, all));
  // The sample mean estimates the full mean within five standard errors.
  for (int c = 0; c < 33; ++c) {
    const double standard_error = 1.0 / all.feature_scale[c] / std::sqrt(5000.0);
    EXPECT_NEAR(a.feature_mean[c], all.feature_mean[c], 5 * standard_error) << "column " << c;
  }
}

TEST(StatsCodebook, ValidateAndSettingsErrors) {
  const std::vector<float> frames = Frames(200, 4);
  CodebookSettings settings;
  settings.clusters = 1;
  EXPECT_THROW(FitCodebook(frames.data(), 200, kDim, settings), Error);
  settings.clusters = 8;
  settings.pca_dim = 35;
  EXPECT_THROW(FitCodebook(frames.data(), 200, kDim, settings), Error);
  settings.pca_dim = 4;
  EXPECT_THROW(FitCodebook(frames.data(), 5, kDim, settings),
               Error);  // fewer frames than clusters
  std::vector<float> bad = frames;
  bad[77] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(FitCodebook(bad.data(), 200, kDim, settings), Error);

  Codebook codebook = FitCodebook(frames.data(), 200, kDim, settings);
  EXPECT_NO_THROW(codebook.Validate());
  Codebook broken = codebook;
  broken.centroids.pop_back();
  EXPECT_THROW(broken.Validate(), Error);
  broken = codebook;
  broken.components[3] = std::numeric_limits<float>::infinity();
  EXPECT_THROW(broken.Validate(), Error);
  std::vector<std::uint16_t> labels(200);
  EXPECT_THROW(LabelFrames(broken, frames.data(), 200, labels.data()), Error);
}

}  // namespace
}  // namespace choreo::stats
