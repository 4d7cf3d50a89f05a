#include "core/metrics/fid.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace choreo::metrics {

Eigen::MatrixXd Covariance(const Eigen::MatrixXd& rows) {
  const Eigen::MatrixXd centred = rows.rowwise() - rows.colwise().mean();
  return (centred.transpose() * centred) / double(rows.rows() - 1);
}

double TraceSqrtProduct(const Eigen::MatrixXd& s1, const Eigen::MatrixXd& s2) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> first(s1);
  // A solver that did not converge counts as a non-finite result (FrechetDistance then retries
  // with the diagonal offset, like Bailando on a non-finite sqrtm).
  if (first.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXd root = first.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  const Eigen::MatrixXd a =
      first.eigenvectors() * root.asDiagonal() * first.eigenvectors().transpose();
  Eigen::MatrixXd product = a * s2 * a;
  product = 0.5 * (product + product.transpose()).eval();  // symmetric up to round-off
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> second(product, Eigen::EigenvaluesOnly);
  if (second.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  return second.eigenvalues().cwiseMax(0.0).cwiseSqrt().sum();
}

FidResult FrechetDistance(const Eigen::MatrixXd& gen, const Eigen::MatrixXd& gt,
                          const FidSettings& settings) {
  Require(gen.rows() >= 2 && gt.rows() >= 2, ErrorKind::kInvalidInput,
          "FID: each set needs at least 2 motions for a covariance; got " +
              std::to_string(gen.rows()) + " generated and " + std::to_string(gt.rows()) +
              " ground truth");
  Require(gen.cols() == gt.cols(), ErrorKind::kInvalidInput,
          "FID: the sets have " + std::to_string(gen.cols()) + " and " + std::to_string(gt.cols()) +
              " feature dimensions");
  Require(gen.allFinite() && gt.allFinite(), ErrorKind::kInvalidInput,
          "FID: a feature value is NaN or infinite");
  const Eigen::MatrixXd s1 = Covariance(gen), s2 = Covariance(gt);
  FidResult result;
  result.mean_term = (gen.colwise().mean() - gt.colwise().mean()).squaredNorm();
  result.trace_gen = s1.trace();
  result.trace_gt = s2.trace();

  const auto trace_with = [&](double offset) {
    const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(s1.rows(), s1.cols()) * offset;
    return TraceSqrtProduct(s1 + id, s2 + id);
  };
  result.offset_used = settings.diagonal_offset;
  result.trace_sqrt = trace_with(settings.diagonal_offset);
  if (!std::isfinite(result.trace_sqrt)) {
    result.retried = true;
    result.offset_used = settings.diagonal_offset + settings.retry_offset;
    result.trace_sqrt = trace_with(result.offset_used);
  }
  Require(std::isfinite(result.trace_sqrt), ErrorKind::kInvalidInput,
          "FID: tr sqrt(S1 S2) is not finite even with a diagonal offset");
  // Bailando: the traces are those of the covariances without the offset.
  result.fid = result.mean_term + result.trace_gen + result.trace_gt - 2.0 * result.trace_sqrt;
  return result;
}

}  // namespace choreo::metrics
