// FID against Bailando's calc_fid (scipy sqrtm) on the reference sets of motion_refs.h5, from the
// joints (features computed here) and from the stored normalised inputs; plus properties.
#include "core/metrics/fid.h"

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include "core/error.h"
#include "core/metrics/feature_normalization.h"
#include "core/metrics/geometric_features.h"
#include "core/metrics/joint_input.h"
#include "core/metrics/kinetic_features.h"
#include "core/util/random.h"
#include "tests/core/metrics_refs.h"

namespace choreo::metrics {
namespace {

Eigen::MatrixXd ReadMatrix(const storage::H5File& file, const std::string& name) {
  storage::Dims dims;
  const std::vector<double> values = file.Read<double>(name, &dims);
  Eigen::MatrixXd m(static_cast<Eigen::Index>(dims[0]), static_cast<Eigen::Index>(dims[1]));
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) m(i, j) = values[std::size_t(i * m.cols() + j)];
  }
  return m;
}

// The reference's sets: GT = all 5 motions, generated = the first 3; zero-start features.
struct ReferenceSets {
  Eigen::MatrixXd gt_k, gen_k, gt_g, gen_g;
};

ReferenceSets FeaturesFromJoints(const storage::H5File& file) {
  const std::vector<std::string> gt = file.AttributeStrings("/", "gt_members");
  const std::vector<std::string> gen = file.AttributeStrings("/", "gen_members");
  ReferenceSets sets;
  sets.gt_k.resize(Eigen::Index(gt.size()), kKineticFeatureDim);
  sets.gt_g.resize(Eigen::Index(gt.size()), kGeometricFeatureDim);
  for (std::size_t i = 0; i < gt.size(); ++i) {
    const motion::JointPositions joints = ZeroStart(refs::Joints(file, gt[i]));
    const KineticFeatureVector k = KineticFeatures(joints);
    const GeometricFeatureVector g = GeometricFeatures(joints);
    for (int d = 0; d < kKineticFeatureDim; ++d) sets.gt_k(Eigen::Index(i), d) = k[std::size_t(d)];
    for (int d = 0; d < kGeometricFeatureDim; ++d)
      sets.gt_g(Eigen::Index(i), d) = g[std::size_t(d)];
  }
  // The generated members are GT rows (same motions): pick them by name.
  sets.gen_k.resize(Eigen::Index(gen.size()), kKineticFeatureDim);
  sets.gen_g.resize(Eigen::Index(gen.size()), kGeometricFeatureDim);
  for (std::size_t i = 0; i < gen.size(); ++i) {
    const auto row = Eigen::Index(std::find(gt.begin(), gt.end(), gen[i]) - gt.begin());
    sets.gen_k.row(Eigen::Index(i)) = sets.gt_k.row(row);
    sets.gen_g.row(Eigen::Index(i)) = sets.gt_g.row(row);
  }
  return sets;
}

TEST(Fid, FromJointsMatchesBailandoOnTheReferenceSets) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File file = refs::Open();
  const ReferenceSets sets = FeaturesFromJoints(file);
  const NormalizedFeatures k = NormalizeByGroundTruth(sets.gt_k, sets.gen_k);
  const NormalizedFeatures g = NormalizeByGroundTruth(sets.gt_g, sets.gen_g);
  EXPECT_EQ(k.zero_std_dims, 0);
  EXPECT_EQ(g.zero_std_dims, 0);
  const FidResult fid_k = FrechetDistance(k.pred, k.gt);
  const FidResult fid_g = FrechetDistance(g.pred, g.gt);
  EXPECT_FALSE(fid_k.retried);
  EXPECT_TRUE(refs::NearRelative(fid_k.fid, file.AttributeDouble("/", "fid_k"), 1e-4));
  EXPECT_TRUE(refs::NearRelative(fid_g.fid, file.AttributeDouble("/", "fid_g"), 1e-4));
  // scipy's sqrtm trace (real part) and ours agree to round-off.
  EXPECT_NEAR(fid_k.trace_sqrt, file.AttributeDouble("/", "sqrtm_k_trace_covmean_real"), 1e-4);
  EXPECT_NEAR(fid_g.trace_sqrt, file.AttributeDouble("/", "sqrtm_g_trace_covmean_real"), 1e-4);
  // The normalised matrices themselves agree with Bailando's float32 ones.
  const Eigen::MatrixXd ref_gt = ReadMatrix(file, "/fid_inputs/gt_norm_k");
  EXPECT_LT((k.gt - ref_gt).cwiseAbs().maxCoeff(), 1e-5 * ref_gt.cwiseAbs().maxCoeff());
}

TEST(Fid, FromStoredInputsMatchesTheEigenReference) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File file = refs::Open();
  for (const char* kind : {"k", "g"}) {
    const std::string s = kind;
    const Eigen::MatrixXd gen = ReadMatrix(file, "/fid_inputs/gen_norm_" + s);
    const Eigen::MatrixXd gt = ReadMatrix(file, "/fid_inputs/gt_norm_" + s);
    EXPECT_NEAR(FrechetDistance(gen, gt).fid, file.AttributeDouble("/", "fid_" + s + "_eig_noeps"),
                1e-4)
        << s;
    FidSettings forced;
    forced.diagonal_offset = 1e-5;
    EXPECT_NEAR(FrechetDistance(gen, gt, forced).fid,
                file.AttributeDouble("/", "fid_" + s + "_eig_eps1e-5"), 1e-4)
        << s;
    EXPECT_TRUE(refs::NearRelative(FrechetDistance(gen, gt).fid,
                                   file.AttributeDouble("/", "fid_" + s), 1e-4))
        << s;
  }
}

Eigen::MatrixXd RandomRows(int rows, int cols, std::uint64_t seed, double scale = 1.0) {
  util::Random rng(seed);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    m.data()[i] = scale * (rng.Uniform() - 0.5);
  }
  return m;
}

TEST(Fid, IsZeroForIdenticalSetsAndTheMeanShiftForShiftedOnes) {
  const Eigen::MatrixXd a = RandomRows(50, 6, 1);
  EXPECT_NEAR(FrechetDistance(a, a).fid, 0.0, 1e-10);
  Eigen::RowVectorXd shift(6);
  shift << 1, -2, 0.5, 0, 3, -1;
  const Eigen::MatrixXd b = a.rowwise() + shift;
  EXPECT_NEAR(FrechetDistance(b, a).fid, shift.squaredNorm(), 1e-9);
}

// Diagonal covariances: tr sqrt(S1 S2) = sum sqrt(s1_i s2_i).
TEST(Fid, TraceSqrtProductOfCommutingMatrices) {
  Eigen::MatrixXd s1 = Eigen::MatrixXd::Zero(3, 3), s2 = Eigen::MatrixXd::Zero(3, 3);
  s1.diagonal() << 4, 9, 1;
  s2.diagonal() << 1, 4, 7;
  EXPECT_NEAR(TraceSqrtProduct(s1, s2), 2 + 6 + std::sqrt(7.0), 1e-12);
  // A rotated pair: the trace is similarity invariant.
  const Eigen::MatrixXd q = Eigen::MatrixXd(RandomRows(3, 3, 7).householderQr().householderQ());
  EXPECT_NEAR(TraceSqrtProduct(q * s1 * q.transpose(), q * s2 * q.transpose()), 8 + std::sqrt(7.0),
              1e-12);
  // Singular: a zero eigenvalue comes back as round-off (~1e-16), whose square root (~1e-8) is
  // what the clamped method can be off by.
  s1(2, 2) = 0.0;
  EXPECT_NEAR(TraceSqrtProduct(q * s1 * q.transpose(), q * s2 * q.transpose()), 8.0, 1e-6);
}

// Against an independent general square root (Eigen's Schur-based sqrt, what scipy's sqrtm does)
// where the product is well conditioned: more motions than dimensions.
TEST(Fid, TraceSqrtProductAgreesWithAGeneralMatrixSquareRoot) {
  const Eigen::MatrixXd s1 = Covariance(RandomRows(40, 8, 11));
  const Eigen::MatrixXd s2 = Covariance(RandomRows(60, 8, 12, 3.0));
  const Eigen::MatrixXd root = (s1 * s2).sqrt();
  EXPECT_NEAR(TraceSqrtProduct(s1, s2), root.trace(), 1e-10 * root.trace());
  EXPECT_NEAR(TraceSqrtProduct(s2, s1), root.trace(), 1e-10 * root.trace());
}

TEST(Fid, IsSymmetricAndNonNegativeOnSingularCovariances) {
  const Eigen::MatrixXd a = RandomRows(5, 20, 2), b = RandomRows(8, 20, 3, 2.0);
  const double ab = FrechetDistance(a, b).fid, ba = FrechetDistance(b, a).fid;
  // Rank 4 times rank 7 in 20 dims: the ~9 round-off eigenvalues contribute their square roots
  // (~1e-8 each) differently in the two orders.
  EXPECT_NEAR(ab, ba, 1e-6 * ab);
  EXPECT_GT(ab, 0.0);
}

TEST(Fid, RejectsSetsItCannotScore) {
  const Eigen::MatrixXd one = RandomRows(1, 4, 4), two = RandomRows(2, 4, 5);
  EXPECT_THROW(FrechetDistance(one, two), Error);
  EXPECT_THROW(FrechetDistance(two, RandomRows(2, 5, 6)), Error);
  Eigen::MatrixXd nan = two;
  nan(0, 0) = std::nan("");
  EXPECT_THROW(FrechetDistance(nan, two), Error);
  // Finite inputs whose covariance overflows: the retry runs and then gives up clearly.
  try {
    FrechetDistance(RandomRows(3, 4, 8, 1e300), two);
    FAIL() << "overflow accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
}

TEST(FeatureNormalization, UsesGroundTruthStatisticsOnly) {
  Eigen::MatrixXd gt(3, 2), pred(2, 2);
  gt << 1, 5, 2, 5, 3, 5;
  pred << 2, 5, 4, 6;
  const NormalizedFeatures n = NormalizeByGroundTruth(gt, pred);
  const double sd = std::sqrt(2.0 / 3.0);  // ddof 0
  EXPECT_NEAR(n.gt(0, 0), -1.0 / (sd + 1e-10), 1e-12);
  EXPECT_NEAR(n.pred(1, 0), 2.0 / (sd + 1e-10), 1e-12);
  EXPECT_EQ(n.zero_std_dims, 1);  // column 1 is constant
  EXPECT_NEAR(n.pred(1, 1), 1e10, 1e-2);
  EXPECT_THROW(NormalizeByGroundTruth(gt.topRows(1), pred), Error);  // GT set of one
  EXPECT_THROW(NormalizeByGroundTruth(gt, pred.topRows(0)), Error);
}

}  // namespace
}  // namespace choreo::metrics
