// Principal component analysis of centred (z-scored) rows: the eigenvectors of the covariance
// matrix with the largest eigenvalues, from Eigen's symmetric (self-adjoint) eigensolver.
#pragma once

#include <cstddef>
#include <vector>

namespace choreo::stats {

struct Pca {
  int input_dim = 0;
  int output_dim = 0;
  std::vector<double> components;  // output_dim x input_dim, rows are unit principal axes
  std::vector<double> variances;   // output_dim eigenvalues, descending
};

// The covariance (1/count) sum r r^T of `count` rows of `dim` values, accumulated in double over
// fixed blocks and reduced in block order. Row-major dim x dim.
std::vector<double> Covariance(const float* rows, std::size_t count, int dim);

// The `output_dim` leading principal axes. Rows are taken as already centred. Sign convention,
// so the result is unique: in each axis the entry of largest magnitude (the first, on a tie) is
// positive. Equal eigenvalues keep the solver's order, which is deterministic for equal input.
Pca FitPca(const float* rows, std::size_t count, int dim, int output_dim);

// out[r][k] = sum_c components[k][c] rows[r][c] in float (summed in c order): `count` rows of
// `input_dim` values to `output_dim` values.
void Project(const float* components, int output_dim, int input_dim, const float* rows,
             std::size_t count, float* out);

}  // namespace choreo::stats
