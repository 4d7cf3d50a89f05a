#include "core/stats/zscore.h"

#include <cmath>

#include "core/error.h"
#include "core/stats/blocks.h"

namespace choreo::stats {
namespace {

// Per-column sums of f(row value, column) over all rows, reduced in block order (across ranks too).
template <typename F>
std::vector<double> ColumnSums(const float* rows, std::size_t count, int dim, F f) {
  const std::size_t d = static_cast<std::size_t>(dim);
  const std::vector<double> partial =
      BlockPartials(count, d, [&](std::size_t, std::size_t begin, std::size_t end, double* sums) {
        for (std::size_t r = begin; r < end; ++r) {
          const float* row = rows + r * d;
          for (std::size_t c = 0; c < d; ++c) sums[c] += f(row[c], c);
        }
      });
  std::vector<double> total(d, 0.0);
  for (std::size_t b = 0; b < BlockCount(count); ++b) {
    for (std::size_t c = 0; c < d; ++c) total[c] += partial[b * d + c];
  }
  return total;
}

}  // namespace

ZScore FitZScore(const float* rows, std::size_t count, int dim) {
  Require(count > 0 && dim > 0, ErrorKind::kInvalidInput, "z-score: no data");
  const double n = static_cast<double>(count);
  ZScore z;
  z.mean = ColumnSums(rows, count, dim, [](float v, std::size_t) { return double(v); });
  for (double& m : z.mean) m /= n;
  const std::vector<double>& mean = z.mean;
  std::vector<double> squares = ColumnSums(rows, count, dim, [&](float v, std::size_t c) {
    const double deviation = double(v) - mean[c];
    return deviation * deviation;
  });
  z.scale.resize(static_cast<std::size_t>(dim));
  for (int c = 0; c < dim; ++c) {
    const double deviation = std::sqrt(squares[c] / n);
    // Below float resolution of the mean the column is constant up to rounding.
    const double floor = 1e-6 * std::abs(z.mean[c]) + 1e-12;
    z.scale[c] = deviation > floor ? 1.0 / deviation : 0.0;
  }
  return z;
}

void ApplyZScore(const float* mean, const float* scale, int dim, const float* rows,
                 std::size_t count, float* out) {
  const std::size_t d = static_cast<std::size_t>(dim);
  for (std::size_t r = 0; r < count; ++r) {
    const float* in = rows + r * d;
    float* o = out + r * d;
#pragma omp simd
    for (std::size_t c = 0; c < d; ++c) o[c] = (in[c] - mean[c]) * scale[c];
  }
}

}  // namespace choreo::stats
