#include "core/stats/pca.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "core/error.h"
#include "tests/core/stats_test_data.h"

namespace choreo::stats {
namespace {

// Brute-force baseline: cyclic Jacobi rotations on a symmetric matrix (row-major n x n) until
// the off-diagonal vanishes. Returns eigenvalues and eigenvectors (columns of v).
void Jacobi(std::vector<double> a, int n, std::vector<double>* values, std::vector<double>* v) {
  v->assign(std::size_t(n) * n, 0.0);
  for (int i = 0; i < n; ++i) (*v)[i * n + i] = 1.0;
  for (int sweep = 0; sweep < 100; ++sweep) {
    double off = 0;
    for (int p = 0; p < n; ++p)
      for (int q = p + 1; q < n; ++q) off += a[p * n + q] * a[p * n + q];
    if (off < 1e-30) break;
    for (int p = 0; p < n; ++p) {
      for (int q = p + 1; q < n; ++q) {
        if (std::abs(a[p * n + q]) < 1e-300) continue;
        const double theta = (a[q * n + q] - a[p * n + p]) / (2 * a[p * n + q]);
        const double t = (theta >= 0 ? 1 : -1) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < n; ++k) {  // A <- A J
          const double akp = a[k * n + p], akq = a[k * n + q];
          a[k * n + p] = c * akp - s * akq;
          a[k * n + q] = s * akp + c * akq;
        }
        for (int k = 0; k < n; ++k) {  // A <- J^T A
          const double apk = a[p * n + k], aqk = a[q * n + k];
          a[p * n + k] = c * apk - s * aqk;
          a[q * n + k] = s * apk + c * aqk;
        }
        for (int k = 0; k < n; ++k) {
          const double vkp = (*v)[k * n + p], vkq = (*v)[k * n + q];
          (*v)[k * n + p] = c * vkp - s * vkq;
          (*v)[k * n + q] = s * vkp + c * vkq;
        }
      }
    }
  }
  values->resize(n);
  for (int i = 0; i < n; ++i) (*values)[i] = a[i * n + i];
}

// Rows with a known, strongly anisotropic covariance: x = M g with M mixing 6 dimensions.
std::vector<float> CorrelatedRows(std::size_t count, int dim, std::uint64_t seed) {
  const std::vector<double> mix = testdata::Gaussian(std::size_t(dim) * dim, seed + 100);
  const std::vector<double> g = testdata::Gaussian(count * dim, seed);
  std::vector<float> rows(count * dim);
  for (std::size_t r = 0; r < count; ++r) {
    for (int i = 0; i < dim; ++i) {
      double x = 0;
      // Scaling column j by (j + 1) separates the eigenvalues.
      for (int j = 0; j < dim; ++j) x += mix[i * dim + j] * (j + 1) * g[r * dim + j];
      rows[r * dim + i] = float(x);
    }
  }
  return rows;
}

TEST(StatsPca, CovarianceMatchesDirectSum) {
  const int dim = 5;
  const std::size_t count = 9000;
  const std::vector<float> rows = CorrelatedRows(count, dim, 3);
  const std::vector<double> c = Covariance(rows.data(), count, dim);
  for (int i = 0; i < dim; ++i) {
    for (int j = 0; j < dim; ++j) {
      double direct = 0;
      for (std::size_t r = 0; r < count; ++r)
        direct += double(rows[r * dim + i]) * rows[r * dim + j];
      direct /= count;
      EXPECT_NEAR(c[i * dim + j], direct, 1e-9 * (1 + std::abs(direct)));
    }
  }
}

TEST(StatsPca, AgreesWithBruteForceJacobi) {
  const int dim = 6, out_dim = 4;
  const std::size_t count = 20000;
  const std::vector<float> rows = CorrelatedRows(count, dim, 7);
  const Pca pca = FitPca(rows.data(), count, dim, out_dim);
  ASSERT_EQ(pca.components.size(), std::size_t(out_dim * dim));

  std::vector<double> values, vectors;
  Jacobi(Covariance(rows.data(), count, dim), dim, &values, &vectors);
  std::vector<int> order(dim);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return values[a] > values[b]; });
  for (int k = 0; k < out_dim; ++k) {
    const int j = order[k];
    EXPECT_NEAR(pca.variances[k], values[j], 1e-8 * values[j]) << "axis " << k;
    double dot = 0, norm = 0;
    for (int i = 0; i < dim; ++i) {
      dot += pca.components[k * dim + i] * vectors[i * dim + j];
      norm += pca.components[k * dim + i] * pca.components[k * dim + i];
    }
    EXPECT_NEAR(norm, 1.0, 1e-12);
    EXPECT_NEAR(std::abs(dot), 1.0, 1e-8) << "axis " << k << " differs from the Jacobi axis";
    if (k > 0) {
      EXPECT_GT(pca.variances[k - 1], pca.variances[k]);
    }
    // Sign convention: the largest-magnitude entry is positive.
    const double* axis = pca.components.data() + k * dim;
    const double* largest = std::max_element(
        axis, axis + dim, [](double a, double b) { return std::abs(a) < std::abs(b); });
    EXPECT_GT(*largest, 0.0);
  }
}

TEST(StatsPca, FirstAxisBeatsEveryRandomDirection) {
  const int dim = 4;
  const std::size_t count = 5000;
  const std::vector<float> rows = CorrelatedRows(count, dim, 11);
  const Pca pca = FitPca(rows.data(), count, dim, 1);
  const auto variance_along = [&](const double* u) {
    double s = 0;
    for (std::size_t r = 0; r < count; ++r) {
      double x = 0;
      for (int i = 0; i < dim; ++i) x += u[i] * rows[r * dim + i];
      s += x * x;
    }
    return s / count;
  };
  const double best = variance_along(pca.components.data());
  EXPECT_NEAR(best, pca.variances[0], 1e-6 * best);
  const std::vector<double> g = testdata::Gaussian(200 * dim, 12);
  for (int t = 0; t < 200; ++t) {
    std::vector<double> u(g.begin() + t * dim, g.begin() + (t + 1) * dim);
    double n = 0;
    for (double x : u) n += x * x;
    for (double& x : u) x /= std::sqrt(n);
    EXPECT_LE(variance_along(u.data()), best * (1 + 1e-12));
  }
}

TEST(StatsPca, DeterministicAtAnyThreadCount) {
  const std::vector<float> rows = CorrelatedRows(30000, 8, 5);
  const Pca one = testdata::WithThreads(1, [&] { return FitPca(rows.data(), 30000, 8, 5); });
  const Pca two = testdata::WithThreads(2, [&] { return FitPca(rows.data(), 30000, 8, 5); });
  const Pca four = testdata::WithThreads(4, [&] { return FitPca(rows.data(), 30000, 8, 5); });
  EXPECT_EQ(one.components, two.components);
  EXPECT_EQ(one.components, four.components);
  EXPECT_EQ(one.variances, four.variances);
}

TEST(StatsPca, ProjectIsTheDotProductWithEachAxis) {
  const std::vector<float> components = {1, 0, 0, 0, 0.6f, 0.8f};  // 2 x 3
  const std::vector<float> rows = {1, 2, 3, -1, 0.5f, 4};
  std::vector<float> out(4);
  Project(components.data(), 2, 3, rows.data(), 2, out.data());
  EXPECT_FLOAT_EQ(out[0], 1);
  EXPECT_FLOAT_EQ(out[1], 0.6f * 2 + 0.8f * 3);
  EXPECT_FLOAT_EQ(out[2], -1);
  EXPECT_FLOAT_EQ(out[3], 0.6f * 0.5f + 0.8f * 4);
}

TEST(StatsPca, RejectsBadDimension) {
  const std::vector<float> rows(30, 1.0f);
  EXPECT_THROW(FitPca(rows.data(), 10, 3, 4), Error);
  EXPECT_THROW(FitPca(rows.data(), 10, 3, 0), Error);
  EXPECT_THROW(FitPca(rows.data(), 0, 3, 2), Error);
}

}  // namespace
}  // namespace choreo::stats
