#include "core/stats/pca.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/error.h"
#include "core/stats/blocks.h"

namespace choreo::stats {

std::vector<double> Covariance(const float* rows, std::size_t count, int dim) {
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const std::size_t d = static_cast<std::size_t>(dim);
  const std::size_t blocks = BlockCount(count);
  const std::vector<double> partial = BlockPartials(
      count, d * d, [&](std::size_t, std::size_t begin, std::size_t end, double* out) {
        const Eigen::Map<
            const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
            x(rows + begin * d, static_cast<Eigen::Index>(end - begin), dim);
        const Matrix xd = x.cast<double>();
        Eigen::Map<Matrix>(out, dim, dim) = xd.transpose() * xd;
      });
  Matrix total = Matrix::Zero(dim, dim);
  for (std::size_t b = 0; b < blocks; ++b) {
    total += Eigen::Map<const Matrix>(partial.data() + b * d * d, dim, dim);
  }
  total /= static_cast<double>(count);
  return std::vector<double>(total.data(), total.data() + d * d);
}

Pca FitPca(const float* rows, std::size_t count, int dim, int output_dim) {
  Require(count > 0, ErrorKind::kInvalidInput, "PCA: no data");
  Require(
      output_dim >= 1 && output_dim <= dim, ErrorKind::kInvalidInput,
      "PCA: output dimension " + std::to_string(output_dim) + " outside 1.." + std::to_string(dim));
  const std::vector<double> covariance = Covariance(rows, count, dim);
  const Eigen::Map<const Eigen::MatrixXd> c(covariance.data(), dim, dim);  // symmetric
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(c);
  Require(solver.info() == Eigen::Success, ErrorKind::kInvalidInput,
          "PCA: eigendecomposition did not converge");
  // Eigen returns ascending eigenvalues; take them from the top.
  Pca pca;
  pca.input_dim = dim;
  pca.output_dim = output_dim;
  pca.components.resize(static_cast<std::size_t>(output_dim) * dim);
  pca.variances.resize(static_cast<std::size_t>(output_dim));
  for (int k = 0; k < output_dim; ++k) {
    const int column = dim - 1 - k;
    Eigen::VectorXd axis = solver.eigenvectors().col(column);
    int largest = 0;
    for (int i = 1; i < dim; ++i) {
      if (std::abs(axis[i]) > std::abs(axis[largest])) largest = i;
    }
    if (axis[largest] < 0) axis = -axis;
    for (int i = 0; i < dim; ++i) pca.components[std::size_t(k) * dim + i] = axis[i];
    pca.variances[k] = std::max(0.0, solver.eigenvalues()[column]);
  }
  return pca;
}

void Project(const float* components, int output_dim, int input_dim, const float* rows,
             std::size_t count, float* out) {
  const std::size_t in = static_cast<std::size_t>(input_dim);
  const std::size_t od = static_cast<std::size_t>(output_dim);
  // Transposed axes let the loop run across outputs: each output still sums its terms in input
  // order (no reassociation, so the result never depends on alignment or vector width).
  std::vector<float> transposed(in * od);
  for (std::size_t k = 0; k < od; ++k) {
    for (std::size_t c = 0; c < in; ++c) transposed[c * od + k] = components[k * in + c];
  }
  for (std::size_t r = 0; r < count; ++r) {
    const float* x = rows + r * in;
    float* y = out + r * od;
    for (std::size_t k = 0; k < od; ++k) y[k] = 0.0f;
    for (std::size_t c = 0; c < in; ++c) {
      const float xc = x[c];
      const float* axis = transposed.data() + c * od;
#pragma omp simd
      for (std::size_t k = 0; k < od; ++k) y[k] += axis[k] * xc;
    }
  }
}

}  // namespace choreo::stats
