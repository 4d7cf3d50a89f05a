// Z-score normalisation: per column, subtract the mean and divide by the standard deviation
// (population, ddof 0). A constant column gets scale 0, so it maps to 0 instead of blowing up.
#pragma once

#include <cstddef>
#include <vector>

namespace choreo::stats {

struct ZScore {
  std::vector<double> mean;   // dim
  std::vector<double> scale;  // dim: 1 / standard deviation, 0 for a constant column
};

// Column statistics of `count` rows of `dim` values (row-major). Two passes (mean, then squared
// deviations), each reduced over fixed blocks in block order: deterministic at any thread count.
ZScore FitZScore(const float* rows, std::size_t count, int dim);

// out[r][c] = (rows[r][c] - mean[c]) * scale[c], in float, for `count` rows.
void ApplyZScore(const float* mean, const float* scale, int dim, const float* rows,
                 std::size_t count, float* out);

}  // namespace choreo::stats
