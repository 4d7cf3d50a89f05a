// Bailando's `normalize(gt, pred)` (utils/metrics_new.py): both feature sets are z-scored with the
// ground-truth statistics, x' = (x - mean_gt) / (std_gt + 1e-10), std with ddof 0. FID and Dist
// are computed on the result. Rows are motions, columns feature dimensions.
#pragma once

#include <Eigen/Core>

namespace choreo::metrics {

struct NormalizedFeatures {
  Eigen::MatrixXd gt;
  Eigen::MatrixXd pred;
  Eigen::RowVectorXd mean;  // of gt
  Eigen::RowVectorXd std;   // of gt, ddof 0 (before the epsilon)
  // Dimensions where the ground truth is constant: their z-scores are (x - mean) / 1e-10, which
  // is huge for any prediction that differs. Bailando keeps them; the caller should warn.
  int zero_std_dims = 0;
};

inline constexpr double kNormalizationEpsilon = 1e-10;

// Throws Error(kInvalidInput) if gt has fewer than 2 rows (a set of one has no spread), pred is
// empty, the column counts differ, or any value is not finite.
NormalizedFeatures NormalizeByGroundTruth(const Eigen::MatrixXd& gt, const Eigen::MatrixXd& pred,
                                          double epsilon = kNormalizationEpsilon);

}  // namespace choreo::metrics
