#include "core/motion/pose_alignment.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "core/motion/forward_kinematics.h"
#include "core/motion/quaternion.h"
#include "core/util/random.h"
#include "tests/support/random_motion.h"

namespace choreo::motion {
namespace {

using Pose = std::array<double, kJointCount * 3>;

Pose FkPose(const Motion& m, int frame) {
  Pose p;
  ForwardKinematicsPose(m.root_positions[frame],
                        &m.local_rotations[std::size_t(frame) * kJointCount], p.data());
  return p;
}

Pose Transformed(const Pose& p, const HorizontalTransform& t) {
  Pose out;
  for (int j = 0; j < kJointCount; ++j) {
    const Eigen::Vector3d q = t.Apply(Eigen::Vector3d(p[3 * j], p[3 * j + 1], p[3 * j + 2]));
    for (int k = 0; k < 3; ++k) out[3 * j + k] = q[k];
  }
  return out;
}

double Wrap(double angle) {
  return std::remainder(angle, 2 * M_PI);
}

// D for a fixed theta with the best translation for it: the centroids must coincide.
double DistanceAtAngle(const Pose& a, const Pose& b, double theta) {
  HorizontalTransform t{theta, 0, 0};
  const Pose rotated = Transformed(b, t);
  double dx = 0, dz = 0;
  for (int j = 0; j < kJointCount; ++j)
    dx += a[3 * j] - rotated[3 * j], dz += a[3 * j + 2] - rotated[3 * j + 2];
  t.x0 = dx / kJointCount, t.z0 = dz / kJointCount;
  const Pose moved = Transformed(b, t);
  double sum = 0;
  for (int i = 0; i < kJointCount * 3; ++i) sum += (a[i] - moved[i]) * (a[i] - moved[i]);
  return std::sqrt(sum);
}

TEST(MotionPoseAlignment, RecoversAKnownYawAndTranslation) {
  const Motion m = testing::RandomMotion(40, 7);
  util::Random rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const Pose b = FkPose(m, trial);
    const HorizontalTransform applied{rng.Uniform(-M_PI, M_PI), rng.Uniform(-5, 5),
                                      rng.Uniform(-5, 5)};
    const Pose a = Transformed(b, applied);
    const PoseAlignment found = AlignPoses(a.data(), b.data());
    EXPECT_NEAR(Wrap(found.transform.theta - applied.theta), 0.0, 1e-9);
    EXPECT_NEAR(found.transform.x0, applied.x0, 1e-9);
    EXPECT_NEAR(found.transform.z0, applied.z0, 1e-9);
    EXPECT_NEAR(found.distance, 0.0, 1e-9);
  }
}

TEST(MotionPoseAlignment, NeverBeatenByABruteForceSearchOverTheAngle) {
  const Motion m = testing::RandomMotion(60, 3, 2.5);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose a = FkPose(m, trial), b = FkPose(m, 59 - trial);
    const PoseAlignment found = AlignPoses(a.data(), b.data());
    // The closed form reproduces its own claimed distance...
    EXPECT_NEAR(DistanceAtAngle(a, b, found.transform.theta), found.distance, 1e-12);
    // ...and no angle of a fine grid does better.
    double best = 1e300;
    for (int step = 0; step < 7200; ++step) {
      best = std::min(best, DistanceAtAngle(a, b, -M_PI + step * (2 * M_PI / 7200)));
    }
    EXPECT_LE(found.distance, best + 1e-12);
    EXPECT_GT(found.distance, 0.0);
  }
}

TEST(MotionPoseAlignment, DistanceIsInvariantToYawAndTranslationOfEitherPose) {
  const Motion m = testing::RandomMotion(30, 5, 2.0);
  util::Random rng(13);
  for (int trial = 0; trial < 25; ++trial) {
    const Pose a = FkPose(m, trial), b = FkPose(m, 29 - trial);
    const double d = PoseDistance(a.data(), b.data());
    const HorizontalTransform t1{rng.Uniform(-4, 4), rng.Uniform(-3, 3), rng.Uniform(-3, 3)};
    const HorizontalTransform t2{rng.Uniform(-4, 4), rng.Uniform(-3, 3), rng.Uniform(-3, 3)};
    EXPECT_NEAR(PoseDistance(Transformed(a, t1).data(), b.data()), d, 1e-10);
    EXPECT_NEAR(PoseDistance(a.data(), Transformed(b, t2).data()), d, 1e-10);
    EXPECT_NEAR(PoseDistance(Transformed(a, t1).data(), Transformed(b, t2).data()), d, 1e-10);
    // D is symmetric, and the transform of (b, a) undoes the one of (a, b).
    const PoseAlignment ab = AlignPoses(a.data(), b.data());
    const PoseAlignment ba = AlignPoses(b.data(), a.data());
    EXPECT_NEAR(ba.distance, d, 1e-10);
    const HorizontalTransform inverse = ab.transform.Inverse();
    EXPECT_NEAR(Wrap(ba.transform.theta - inverse.theta), 0.0, 1e-9);
    EXPECT_NEAR(ba.transform.x0, inverse.x0, 1e-9);
    EXPECT_NEAR(ba.transform.z0, inverse.z0, 1e-9);
  }
}

TEST(MotionPoseAlignment, AlignJointsOverEveryJointIsAlignPoses) {
  const Motion m = testing::RandomMotion(20, 9, 2.0);
  std::array<int, kJointCount> all;
  for (int j = 0; j < kJointCount; ++j) all[std::size_t(j)] = j;
  for (int trial = 0; trial < 10; ++trial) {
    const Pose a = FkPose(m, trial), b = FkPose(m, 19 - trial);
    const PoseAlignment whole = AlignPoses(a.data(), b.data());
    const PoseAlignment listed = AlignJoints(a.data(), b.data(), all.data(), kJointCount);
    // Bit for bit: the paper's method places its segments with AlignPoses.
    EXPECT_EQ(listed.transform.theta, whole.transform.theta);
    EXPECT_EQ(listed.transform.x0, whole.transform.x0);
    EXPECT_EQ(listed.transform.z0, whole.transform.z0);
    EXPECT_EQ(listed.distance, whole.distance);
  }
}

TEST(MotionPoseAlignment, AlignJointsFitsOnlyTheListedJoints) {
  // a's feet are b's moved by a known transform; the rest of a's body is another pose.
  const Motion m = testing::RandomMotion(30, 17, 2.5);
  const int feet[] = {kLeftAnkle, kLeftToes, kRightAnkle, kRightToes};
  util::Random rng(5);
  for (int trial = 0; trial < 15; ++trial) {
    const Pose b = FkPose(m, trial);
    const HorizontalTransform applied{rng.Uniform(-M_PI, M_PI), rng.Uniform(-3, 3),
                                      rng.Uniform(-3, 3)};
    Pose a = Transformed(FkPose(m, 29 - trial), applied);
    const Pose b_moved = Transformed(b, applied);
    for (const int j : feet)
      for (int k = 0; k < 3; ++k) a[3 * j + k] = b_moved[3 * j + k];
    const PoseAlignment found = AlignJoints(a.data(), b.data(), feet, 4);
    EXPECT_NEAR(Wrap(found.transform.theta - applied.theta), 0.0, 1e-9);
    EXPECT_NEAR(found.transform.x0, applied.x0, 1e-9);
    EXPECT_NEAR(found.transform.z0, applied.z0, 1e-9);
    EXPECT_NEAR(found.distance, 0.0, 1e-9);  // the other joints do not count
    EXPECT_GT(AlignPoses(a.data(), b.data()).distance, 0.05);
  }
}

TEST(MotionPoseAlignment, TransformAlgebra) {
  const HorizontalTransform t1{0.7, 1.5, -2.0}, t2{-2.1, 0.3, 0.9};
  const Eigen::Vector3d p(0.4, 1.1, -0.6);
  EXPECT_LT((t1.Compose(t2).Apply(p) - t1.Apply(t2.Apply(p))).norm(), 1e-12);
  EXPECT_LT((t1.Inverse().Apply(t1.Apply(p)) - p).norm(), 1e-12);
  EXPECT_LT((t1.Rotation() * p - HorizontalTransform{0.7, 0, 0}.Apply(p)).norm(), 1e-12);
  EXPECT_NEAR(Yaw(t1.Rotation()), 0.7, 1e-12);
}

TEST(MotionPoseAlignment, ApplyTransformMovesEveryJointByT) {
  Motion m = testing::RandomMotion(10, 21);
  const HorizontalTransform t{2.5, -1.0, 3.0};
  Motion moved = m;
  ApplyTransform(t, &moved, 2, 7);
  for (int f = 0; f < 10; ++f) {
    const Pose before = FkPose(m, f), after = FkPose(moved, f);
    const Pose expected = (f >= 2 && f < 7) ? Transformed(before, t) : before;
    for (int i = 0; i < kJointCount * 3; ++i) EXPECT_NEAR(after[i], expected[i], 1e-12) << f;
  }
}

}  // namespace
}  // namespace choreo::motion
