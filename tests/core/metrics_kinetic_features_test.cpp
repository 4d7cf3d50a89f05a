// Kinetic features against the AIST++ API's own output (motion_refs.h5), both the published
// acceleration (with its precedence bug) and the corrected one, with and without the zero start.
#include "core/metrics/kinetic_features.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/metrics/joint_input.h"
#include "tests/core/metrics_refs.h"

namespace choreo::metrics {
namespace {

constexpr double kTolerance = 1e-5;  // relative, the acceptance criterion

void ExpectMatches(const KineticFeatureVector& got, const std::vector<double>& reference,
                   const std::string& what, double tolerance = kTolerance) {
  ASSERT_EQ(reference.size(), got.size()) << what;
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_TRUE(refs::NearRelative(got[k], reference[k], tolerance))
        << what << " feature " << k << " (joint " << k / 3 << ", "
        << "hve"[k % 3] << ")";
  }
}

KineticSettings Corrected() {
  KineticSettings s;
  s.acceleration = AccelerationFormula::kCorrected;
  return s;
}

TEST(KineticFeatures, PublishedMatchesTheApiOnAllReferenceMotions) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File file = refs::Open();
  for (const std::string& stem : refs::Stems(file)) {
    const motion::JointPositions joints = refs::Joints(file, stem);
    const KineticFeatureVector got = KineticFeatures(joints);
    // The float64 values tightly, the float32 ones the API returns at the acceptance tolerance.
    ExpectMatches(got, refs::Dataset(file, stem, "kinetic_features_f64"), stem + " f64", 1e-9);
    ExpectMatches(got, refs::Dataset(file, stem, "kinetic_features"), stem);
  }
}

TEST(KineticFeatures, PublishedZeroStartMatchesTheApi) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File file = refs::Open();
  for (const std::string& stem : refs::Stems(file)) {
    const KineticFeatureVector got = KineticFeatures(ZeroStart(refs::Joints(file, stem)));
    ExpectMatches(got, refs::Dataset(file, stem, "kinetic_features_zero_start_f64"),
                  stem + " zero start f64", 1e-9);
    ExpectMatches(got, refs::Dataset(file, stem, "kinetic_features_zero_start"),
                  stem + " zero start");
  }
}

TEST(KineticFeatures, CorrectedMatchesTheFixedReferenceWithAndWithoutZeroStart) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File file = refs::Open();
  for (const std::string& stem : refs::Stems(file)) {
    const motion::JointPositions joints = refs::Joints(file, stem);
    const std::vector<double> fixed =
        refs::Dataset(file, stem, "kinetic_features_fixed_zero_start");
    ExpectMatches(KineticFeatures(ZeroStart(joints), Corrected()), fixed, stem + " zero start",
                  1e-9);
    // The fixed acceleration is translation invariant: absolute joints give the same numbers.
    ExpectMatches(KineticFeatures(joints, Corrected()), fixed, stem + " absolute");
  }
}

TEST(KineticFeatures, KeyNumbersOfMotionZero) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File file = refs::Open();
  const motion::JointPositions joints = refs::Joints(file, refs::Stems(file)[0]);
  const KineticFeatureVector published = KineticFeatures(joints);
  const KineticFeatureVector corrected = KineticFeatures(ZeroStart(joints), Corrected());
  EXPECT_TRUE(refs::NearRelative(published[0], 0.2343109, 1e-6));
  EXPECT_TRUE(refs::NearRelative(published[2], 5807.7515, 1e-6));
  EXPECT_TRUE(refs::NearRelative(corrected[2], 10.2751250824, 1e-9));
  EXPECT_TRUE(refs::NearRelative(corrected[5], 11.5500293011, 1e-9));
}

// A pose held still at distance r from the origin: the bug's signature. With frame time 1/60 the
// published acceleration is (60 p[m+1] - 61 p[m] + 60 p[m-1]) * 60 = 59 * 60 * p per frame.
TEST(KineticFeatures, StaticPoseShowsThePublishedBugAndNothingWhenCorrected) {
  motion::JointPositions joints;
  joints.frames = 10;
  joints.xyz.resize(std::size_t(joints.frames) * 24 * 3);
  for (int t = 0; t < joints.frames; ++t) {
    for (int j = 0; j < 24; ++j) {
      double* p = joints.Frame(t) + 3 * j;
      p[0] = 0.3;
      p[1] = 0.4 + 0.01 * j;
      p[2] = 0.0;
    }
  }
  const KineticFeatureVector published = KineticFeatures(joints);
  const KineticFeatureVector corrected = KineticFeatures(joints, Corrected());
  for (int j = 0; j < 24; ++j) {
    const double r = std::hypot(0.3, 0.4 + 0.01 * j);
    EXPECT_DOUBLE_EQ(published[3 * j], 0.0);
    EXPECT_DOUBLE_EQ(published[3 * j + 1], 0.0);
    EXPECT_TRUE(refs::NearRelative(published[3 * j + 2], 3540.0 * r, 1e-12)) << j;
    EXPECT_DOUBLE_EQ(corrected[3 * j + 2], 0.0);
  }
}

// Constant velocity: KE is |v|^2 split into horizontal and vertical, the true acceleration is 0.
TEST(KineticFeatures, ConstantVelocityGivesItsSquareAndNoCorrectedAcceleration) {
  motion::JointPositions joints;
  joints.frames = 30;
  joints.xyz.resize(std::size_t(joints.frames) * 24 * 3);
  const double vx = 0.6, vy = -0.9, vz = 1.2;  // m/s
  for (int t = 0; t < joints.frames; ++t) {
    for (int j = 0; j < 24; ++j) {
      double* p = joints.Frame(t) + 3 * j;
      p[0] = 0.1 * j + vx * t / 60.0;
      p[1] = 1.0 + vy * t / 60.0;
      p[2] = vz * t / 60.0;
    }
  }
  const KineticFeatureVector f = KineticFeatures(joints, Corrected());
  for (int j = 0; j < 24; ++j) {
    EXPECT_NEAR(f[3 * j], vx * vx + vz * vz, 1e-9);
    EXPECT_NEAR(f[3 * j + 1], vy * vy, 1e-9);
    EXPECT_NEAR(f[3 * j + 2], 0.0, 1e-7);
  }
}

TEST(KineticFeatures, TooShortOrBadInputIsAClearError) {
  motion::JointPositions joints;
  joints.frames = 2;
  joints.xyz.assign(2 * 24 * 3, 0.5);
  try {
    KineticFeatures(joints);
    FAIL() << "2 frames accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput);
    EXPECT_NE(std::string(e.what()).find("kinetic features needs at least 3"), std::string::npos)
        << e.what();
  }
  joints.frames = 3;
  joints.xyz.assign(3 * 24 * 3, 0.5);
  joints.xyz[100] = std::nan("");
  EXPECT_THROW(KineticFeatures(joints), Error);
  joints.xyz.pop_back();
  EXPECT_THROW(KineticFeatures(joints), Error);
  KineticSettings bad;
  bad.sliding_window = -1;
  EXPECT_THROW(bad.Validate(), Error);
}

}  // namespace
}  // namespace choreo::metrics
