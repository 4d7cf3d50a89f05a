// Dist_k / Dist_g ("Div" in Bailando, "Dist" in FACT/EDGE; REFERENCE.md 1.4): the mean Euclidean
// distance over all unordered pairs of rows, sum_{i<j} |f_i - f_j| / (n (n-1) / 2). Applied to
// features normalised by the ground-truth statistics (feature_normalization.h).
#pragma once

#include <Eigen/Core>

namespace choreo::metrics {

// Rows are motions; needs at least 2 (throws Error(kInvalidInput)).
double AveragePairwiseDistance(const Eigen::MatrixXd& features);

}  // namespace choreo::metrics
