#include "core/metrics/dist.h"

#include <string>

#include "core/error.h"

namespace choreo::metrics {

double AveragePairwiseDistance(const Eigen::MatrixXd& features) {
  const Eigen::Index n = features.rows();
  Require(n >= 2, ErrorKind::kInvalidInput,
          "Dist: needs at least 2 motions, got " + std::to_string(n));
  double sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) sum += (features.row(i) - features.row(j)).norm();
  }
  return sum / (double(n) * double(n - 1) / 2.0);
}

}  // namespace choreo::metrics
