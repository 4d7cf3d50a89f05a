#include "core/metrics/feature_normalization.h"

#include <string>

#include "core/error.h"

namespace choreo::metrics {

NormalizedFeatures NormalizeByGroundTruth(const Eigen::MatrixXd& gt, const Eigen::MatrixXd& pred,
                                          double epsilon) {
  Require(gt.rows() >= 2, ErrorKind::kInvalidInput,
          "feature normalisation: the ground-truth set has " + std::to_string(gt.rows()) +
              " motion(s); its statistics need at least 2");
  Require(pred.rows() >= 1, ErrorKind::kInvalidInput,
          "feature normalisation: the predicted set is empty");
  Require(gt.cols() == pred.cols(), ErrorKind::kInvalidInput,
          "feature normalisation: ground truth has " + std::to_string(gt.cols()) +
              " feature dimensions, prediction " + std::to_string(pred.cols()));
  Require(gt.allFinite() && pred.allFinite(), ErrorKind::kInvalidInput,
          "feature normalisation: a feature value is NaN or infinite");
  NormalizedFeatures out;
  out.mean = gt.colwise().mean();
  const Eigen::MatrixXd centred = gt.rowwise() - out.mean;
  out.std = (centred.array().square().colwise().sum() / double(gt.rows())).sqrt();
  const Eigen::RowVectorXd divisor = out.std.array() + epsilon;
  out.gt = centred.array().rowwise() / divisor.array();
  out.pred = (pred.rowwise() - out.mean).array().rowwise() / divisor.array();
  out.zero_std_dims = int((out.std.array() == 0.0).count());
  return out;
}

}  // namespace choreo::metrics
