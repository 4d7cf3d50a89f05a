// Dist (mean pairwise distance on GT-normalised features) against Bailando's
// calculate_avg_distance on the reference sets of motion_refs.h5.
#include "core/metrics/dist.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/metrics/feature_normalization.h"
#include "core/metrics/geometric_features.h"
#include "core/metrics/joint_input.h"
#include "core/metrics/kinetic_features.h"
#include "tests/core/metrics_refs.h"

namespace choreo::metrics {
namespace {

TEST(Dist, MatchesBailandoOnTheReferenceSets) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File file = refs::Open();
  const std::vector<std::string> gt = file.AttributeStrings("/", "gt_members");
  const std::vector<std::string> gen = file.AttributeStrings("/", "gen_members");
  const auto features = [&](const std::vector<std::string>& stems, bool kinetic) {
    Eigen::MatrixXd m(Eigen::Index(stems.size()),
                      kinetic ? kKineticFeatureDim : kGeometricFeatureDim);
    for (std::size_t i = 0; i < stems.size(); ++i) {
      const motion::JointPositions joints = ZeroStart(refs::Joints(file, stems[i]));
      if (kinetic) {
        const KineticFeatureVector f = KineticFeatures(joints);
        for (int d = 0; d < kKineticFeatureDim; ++d) m(Eigen::Index(i), d) = f[std::size_t(d)];
      } else {
        const GeometricFeatureVector f = GeometricFeatures(joints);
        for (int d = 0; d < kGeometricFeatureDim; ++d) m(Eigen::Index(i), d) = f[std::size_t(d)];
      }
    }
    return m;
  };
  const NormalizedFeatures k = NormalizeByGroundTruth(features(gt, true), features(gen, true));
  const NormalizedFeatures g = NormalizeByGroundTruth(features(gt, false), features(gen, false));
  EXPECT_TRUE(refs::NearRelative(AveragePairwiseDistance(k.pred),
                                 file.AttributeDouble("/", "dist_k_gen"), 1e-4));
  EXPECT_TRUE(refs::NearRelative(AveragePairwiseDistance(k.gt),
                                 file.AttributeDouble("/", "dist_k_gt"), 1e-4));
  EXPECT_TRUE(refs::NearRelative(AveragePairwiseDistance(g.pred),
                                 file.AttributeDouble("/", "dist_g_gen"), 1e-4));
  EXPECT_TRUE(refs::NearRelative(AveragePairwiseDistance(g.gt),
                                 file.AttributeDouble("/", "dist_g_gt"), 1e-4));
}

TEST(Dist, IsTheMeanOverUnorderedPairs) {
  Eigen::MatrixXd m(3, 2);
  m << 0, 0, 3, 4, 0, 8;  // distances 5, 8, 5
  EXPECT_DOUBLE_EQ(AveragePairwiseDistance(m), 6.0);
  EXPECT_THROW(AveragePairwiseDistance(m.topRows(1)), Error);
}

}  // namespace
}  // namespace choreo::metrics
