// Geometric (manual) features against aistplusplus_api manual.py's output (motion_refs.h5).
#include "core/metrics/geometric_features.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/metrics/joint_input.h"
#include "tests/core/metrics_refs.h"

namespace choreo::metrics {
namespace {

void ExpectMatches(const GeometricFeatureVector& got, const std::vector<double>& reference,
                   int frames, const std::string& what) {
  ASSERT_EQ(reference.size(), got.size()) << what;
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_TRUE(refs::NearRelative(got[k], reference[k], 1e-5, 1.0)) << what << " feature " << k;
    // Rates are counts / (T-1): the counts must agree exactly.
    EXPECT_EQ(std::lround(got[k] * (frames - 1)), std::lround(reference[k] * (frames - 1)))
        << what << " feature " << k;
  }
}

TEST(GeometricFeatures, MatchTheApiOnAllReferenceMotions) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File file = refs::Open();
  for (const std::string& stem : refs::Stems(file)) {
    const motion::JointPositions joints = refs::Joints(file, stem);
    ExpectMatches(GeometricFeatures(joints), refs::Dataset(file, stem, "geometric_features"),
                  joints.frames, stem);
    ExpectMatches(GeometricFeatures(ZeroStart(joints)),
                  refs::Dataset(file, stem, "geometric_features_zero_start"), joints.frames,
                  stem + " zero start");
  }
}

TEST(GeometricFeatures, KeyNumbersOfMotionZero) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File file = refs::Open();
  const GeometricFeatureVector f = GeometricFeatures(refs::Joints(file, refs::Stems(file)[0]));
  const double expected[6] = {0.5373913,  0.5252174,   0.36869565,
                              0.20695652, 0.017391304, 0.017391304};
  for (int k = 0; k < 6; ++k) EXPECT_TRUE(refs::NearRelative(f[k], expected[k], 1e-6)) << k;
  // Features 5 and 6 are the same predicate: manual.py ignores f_move's 4th joint.
  EXPECT_EQ(f[4], f[5]);
}

TEST(GeometricFeatures, BodyScaleConstantsAreManualPys) {
  const BodyScale b = ManualFeatureBodyScale();
  EXPECT_NEAR(b.humerus, 0.256838109, 1e-9);
  EXPECT_NEAR(b.shoulder_width, 0.390848359, 1e-9);
  EXPECT_NEAR(b.hip_width, 0.119247066, 1e-9);
}

// The 1/120 time step is part of the definition: halving it (60 fps) fires the speed
// predicates less often, never more.
TEST(GeometricFeatures, VelocityRateChangesOnlyTheSpeedPredicates) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File file = refs::Open();
  const motion::JointPositions joints = refs::Joints(file, refs::Stems(file)[3]);
  GeometricSettings sixty;
  sixty.velocity_fps = 60.0;
  const GeometricFeatureVector published = GeometricFeatures(joints);
  const GeometricFeatureVector slower = GeometricFeatures(joints, sixty);
  for (int k : {12, 13, 21, 22, 31}) EXPECT_LE(slower[k], published[k]) << k;  // f_fast
  for (int k : {6, 7, 8, 14, 15, 16, 17, 18, 19, 20, 23, 24, 25, 26, 27, 28, 29, 30}) {
    EXPECT_EQ(slower[k], published[k]) << k;  // pose-only predicates
  }
  EXPECT_LT(slower[12] + slower[13], published[12] + published[13]);
}

TEST(GeometricFeatures, NeedTwoFinitePoses) {
  motion::JointPositions joints;
  joints.frames = 1;
  joints.xyz.assign(72, 0.0);
  EXPECT_THROW(GeometricFeatures(joints), Error);
  joints.frames = 2;
  joints.xyz.assign(144, 0.0);
  joints.xyz[5] = INFINITY;
  EXPECT_THROW(GeometricFeatures(joints), Error);
}

}  // namespace
}  // namespace choreo::metrics
