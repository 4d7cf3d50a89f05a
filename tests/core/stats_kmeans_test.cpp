#include "core/stats/kmeans.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <set>

#include "core/error.h"
#include "tests/core/stats_test_data.h"

namespace choreo::stats {
namespace {

std::vector<double> RandomCentres(int clusters, int dim, double spread, std::uint64_t seed) {
  std::vector<double> c = testdata::Gaussian(std::size_t(clusters) * dim, seed);
  for (double& x : c) x *= spread;
  return c;
}

// Exact baseline: nearest centroid in double by a plain double loop.
int BruteNearest(const std::vector<float>& centroids, int clusters, int dim, const float* row,
                 double* best_distance) {
  int best = -1;
  *best_distance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < clusters; ++k) {
    double s = 0;
    for (int d = 0; d < dim; ++d) s += std::pow(double(row[d]) - centroids[k * dim + d], 2);
    if (s < *best_distance) *best_distance = s, best = k;
  }
  return best;
}

TEST(StatsKMeans, BitIdenticalAtOneTwoAndFourThreads) {
  const int dim = 16, clusters = 32;
  const std::size_t count = 40000;  // ten blocks
  const std::vector<float> rows =
      testdata::Blobs(count, dim, RandomCentres(48, dim, 1.0, 1), 0.7, 2);
  KMeansSettings settings;
  settings.clusters = clusters;
  settings.seed = 42;
  settings.max_iterations = 30;
  const auto fit = [&] { return FitKMeans(rows.data(), count, dim, settings); };
  const KMeans one = testdata::WithThreads(1, fit);
  const KMeans two = testdata::WithThreads(2, fit);
  const KMeans four = testdata::WithThreads(4, fit);
  ASSERT_EQ(one.centroids.size(), std::size_t(clusters * dim));
  EXPECT_EQ(0, std::memcmp(one.centroids.data(), two.centroids.data(), one.centroids.size() * 4));
  EXPECT_EQ(0, std::memcmp(one.centroids.data(), four.centroids.data(), one.centroids.size() * 4));
  EXPECT_EQ(one.iterations, four.iterations);
  EXPECT_EQ(one.inertia, four.inertia);

  settings.seed = 43;
  const KMeans other = FitKMeans(rows.data(), count, dim, settings);
  EXPECT_NE(0, std::memcmp(one.centroids.data(), other.centroids.data(), one.centroids.size() * 4))
      << "the seed must matter";
}

TEST(StatsKMeans, AssignmentAgreesWithBruteForce) {
  const int dim = 7, clusters = 9;
  const std::size_t count = 12000;
  const std::vector<float> rows =
      testdata::Blobs(count, dim, RandomCentres(20, dim, 1.0, 3), 0.8, 4);
  const std::vector<double> c = RandomCentres(clusters, dim, 1.0, 5);
  const std::vector<float> centroids(c.begin(), c.end());
  std::vector<std::uint16_t> labels(count);
  std::vector<float> distances(count);
  AssignNearest(centroids.data(), clusters, dim, rows.data(), count, labels.data(),
                distances.data());
  std::size_t same = 0;
  for (std::size_t r = 0; r < count; ++r) {
    double best;
    const int brute = BruteNearest(centroids, clusters, dim, rows.data() + r * dim, &best);
    double mine = 0;
    for (int d = 0; d < dim; ++d)
      mine += std::pow(double(rows[r * dim + d]) - centroids[labels[r] * dim + d], 2);
    // Float and double may only disagree on a near-tie.
    ASSERT_LE(mine, best + 1e-5 * (1 + best)) << "row " << r;
    EXPECT_NEAR(distances[r], best, 1e-5 * (1 + best));
    same += labels[r] == brute;
  }
  EXPECT_GE(same, count - 2);
}

TEST(StatsKMeans, ConvergesToTheMeansOfItsAssignment) {
  const int dim = 3, clusters = 5;
  const std::size_t count = 6000;
  const std::vector<float> rows =
      testdata::Blobs(count, dim, RandomCentres(clusters, dim, 10.0, 6), 0.5, 7);
  KMeansSettings settings;
  settings.clusters = clusters;
  const KMeans km = FitKMeans(rows.data(), count, dim, settings);
  EXPECT_TRUE(km.converged);
  std::vector<std::uint16_t> labels(count);
  AssignNearest(km.centroids.data(), clusters, dim, rows.data(), count, labels.data());
  std::vector<double> sums(clusters * dim, 0.0), counts(clusters, 0.0);
  for (std::size_t r = 0; r < count; ++r) {
    counts[labels[r]] += 1;
    for (int d = 0; d < dim; ++d) sums[labels[r] * dim + d] += rows[r * dim + d];
  }
  for (int k = 0; k < clusters; ++k) {
    ASSERT_GT(counts[k], 0);
    for (int d = 0; d < dim; ++d)
      EXPECT_NEAR(km.centroids[k * dim + d], sums[k * dim + d] / counts[k], 1e-4);
  }
  // Well-separated blobs: every blob lands in one cluster of its own.
  std::set<int> seen;
  for (int b = 0; b < clusters; ++b) {
    const int label = labels[b];
    for (std::size_t r = std::size_t(b); r < count; r += clusters) ASSERT_EQ(labels[r], label);
    seen.insert(label);
  }
  EXPECT_EQ(seen.size(), std::size_t(clusters));
  double inertia = 0;
  for (std::size_t r = 0; r < count; ++r) {
    double best;
    BruteNearest(km.centroids, clusters, dim, rows.data() + r * dim, &best);
    inertia += best;
  }
  EXPECT_NEAR(km.inertia, inertia, 1e-4 * inertia);
}

TEST(StatsKMeans, DuplicateRowsAndTooFewRows) {
  std::vector<float> rows(12, 1.0f);  // 4 identical rows of 3
  KMeansSettings settings;
  settings.clusters = 4;
  const KMeans km = FitKMeans(rows.data(), 4, 3, settings);
  for (float c : km.centroids) EXPECT_EQ(c, 1.0f);
  settings.clusters = 5;
  EXPECT_THROW(FitKMeans(rows.data(), 4, 3, settings), Error);
  settings.clusters = 2;
  settings.max_iterations = 0;
  EXPECT_THROW(FitKMeans(rows.data(), 4, 3, settings), Error);
}

}  // namespace
}  // namespace choreo::stats
