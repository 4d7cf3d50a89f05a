// Frechet distance between two feature sets (FID_k, FID_g), as Bailando's calc_fid computes it
// (REFERENCE.md 1.3): |mu1 - mu2|^2 + tr S1 + tr S2 - 2 tr sqrt(S1 S2), covariances with ddof 1.
//
// tr sqrt(S1 S2) is computed without a general matrix square root: S1 S2 is similar to
// A S2 A with A = S1^(1/2), which is symmetric positive semi-definite, so two symmetric
// eigendecompositions suffice (A from S1, then the eigenvalues of A S2 A), with negative
// round-off eigenvalues clamped to 0. This is real by construction, where scipy's sqrtm returns a
// complex matrix with a ~1e-7 imaginary part on singular products (N motions < dims); the real
// parts agree to round-off.
//
// Bailando retries with eps = 1e-5 added to both diagonals when sqrtm is not finite. The
// eigen method on finite input is always finite, so the retry only triggers on a non-finite
// trace; `diagonal_offset` forces the offset (for comparison with the retry branch).
#pragma once

#include <Eigen/Core>

namespace choreo::metrics {

struct FidSettings {
  double retry_offset = 1e-5;    // added to both diagonals when the first trace is not finite
  double diagonal_offset = 0.0;  // added to both diagonals from the start (0 = as published)
};

struct FidResult {
  double fid = 0.0;
  double mean_term = 0.0;    // |mu_gen - mu_gt|^2
  double trace_gen = 0.0;    // tr S_gen
  double trace_gt = 0.0;     // tr S_gt
  double trace_sqrt = 0.0;   // tr sqrt(S_gen S_gt), with the offset if one was used
  double offset_used = 0.0;  // the diagonal offset behind trace_sqrt
  bool retried = false;      // the retry branch ran
};

// Rows are motions. Both sets need at least 2 rows (ddof-1 covariance) and the same columns.
// Throws Error(kInvalidInput) otherwise, or if the trace stays non-finite after the retry.
FidResult FrechetDistance(const Eigen::MatrixXd& gen, const Eigen::MatrixXd& gt,
                          const FidSettings& settings = {});

// tr sqrt(S1 S2) for symmetric positive semi-definite S1, S2 (the two-eigendecomposition method).
double TraceSqrtProduct(const Eigen::MatrixXd& s1, const Eigen::MatrixXd& s2);

// Sample covariance of the rows (ddof 1), like np.cov(x, rowvar=False).
Eigen::MatrixXd Covariance(const Eigen::MatrixXd& rows);

}  // namespace choreo::metrics
