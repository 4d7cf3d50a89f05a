#include "core/motion/transition.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.h"
#include "core/motion/quaternion.h"
#include "tests/support/random_motion.h"

namespace choreo::motion {
namespace {

// Two unrelated motions back to back: a jump at `junction`.
Motion Spliced(int junction, int frames) {
  const Motion a = testing::RandomMotion(frames, 1), b = testing::RandomMotion(frames, 2);
  Motion m = a;
  for (int f = junction; f < frames; ++f) {
    m.root_positions[f] = b.root_positions[f] - b.root_positions[junction] +
                          a.root_positions[junction - 1] + Eigen::Vector3d(0.2, 0.1, -0.2);
    for (int j = 0; j < kJointCount; ++j) m.Rotation(f, j) = b.Rotation(f, j);
  }
  return m;
}

TEST(MotionTransition, KeepsTheLengthAndEveryFrameOutsideTheBlend) {
  const Motion original = Spliced(30, 60);
  Motion m = original;
  BlendTransition(&m, 30);
  ASSERT_EQ(m.FrameCount(), 60);
  for (int f = 0; f < 60; ++f) {
    const bool blended = f >= 29 && f <= 31;  // 3 frames centred on the junction
    bool same = m.root_positions[f] == original.root_positions[f];
    for (int j = 0; j < kJointCount; ++j) {
      same &= m.Rotation(f, j).coeffs() == original.Rotation(f, j).coeffs();
    }
    EXPECT_EQ(same, !blended) << f;
  }
  for (const auto& q : m.local_rotations) EXPECT_NEAR(q.norm(), 1.0, 1e-12);
}

TEST(MotionTransition, SmoothsTheJump) {
  const Motion original = Spliced(30, 60);
  Motion m = original;
  BlendTransition(&m, 30);
  const auto step = [](const Motion& x, int f) {
    return (x.root_positions[f + 1] - x.root_positions[f]).norm();
  };
  const auto turn = [](const Motion& x, int f, int j) {
    return x.Rotation(f + 1, j).angularDistance(x.Rotation(f, j));
  };
  double worst_before = 0, worst_after = 0;
  for (int f = 27; f <= 32; ++f) {
    worst_before = std::max(worst_before, step(original, f));
    worst_after = std::max(worst_after, step(m, f));
  }
  EXPECT_GT(worst_before, 0.25);  // the splice jumps ~0.3 m
  EXPECT_LT(worst_after, 0.12);   // spread over 4 frames
  for (int j = 0; j < kJointCount; ++j) {
    double jump = 0, bridge = 0;
    for (int f = 27; f <= 32; ++f)
      jump = std::max(jump, turn(original, f, j)), bridge = std::max(bridge, turn(m, f, j));
    EXPECT_LE(bridge, std::max(jump, 1e-9) * 0.75 + 0.05) << j;
  }
}

TEST(MotionTransition, LeavesUniformMotionUnchanged) {
  // On constant velocity and angular velocity the fitted bridge is the motion itself.
  Motion m;
  m.Resize(40);
  const Eigen::Vector3d v(0.02, 0.001, -0.01), w(0.01, 0.04, 0.0);
  for (int f = 0; f < 40; ++f) {
    m.root_positions[f] = Eigen::Vector3d(1, 0.9, 0) + f * v;
    for (int j = 0; j < kJointCount; ++j)
      m.Rotation(f, j) = Exp(Eigen::Vector3d(0.1 * j, 0, 0)) * Exp(f * w);
  }
  Motion blended = m;
  TransitionSettings settings;
  settings.blend_frames = 5;
  BlendTransition(&blended, 20, settings);
  for (int f = 0; f < 40; ++f) {
    EXPECT_LT((blended.root_positions[f] - m.root_positions[f]).norm(), 1e-12) << f;
    for (int j = 0; j < kJointCount; ++j) {
      EXPECT_LT(blended.Rotation(f, j).angularDistance(m.Rotation(f, j)), 1e-9) << f;
    }
  }
}

TEST(MotionTransition, NearTheEndsContextsShrinkOrNothingHappens) {
  const Motion original = Spliced(3, 8);
  Motion m = original;
  BlendTransition(&m, 3);  // frames 2..4 replaced, one frame of context before
  EXPECT_NE(m.root_positions[3], original.root_positions[3]);
  EXPECT_EQ(m.root_positions[1], original.root_positions[1]);
  Motion edge = original;
  BlendTransition(&edge, 1);  // frame 0 would be replaced: no frame left before it
  EXPECT_EQ(edge.root_positions, original.root_positions);
  EXPECT_THROW(BlendTransition(&edge, 8), Error);
  TransitionSettings bad;
  bad.blend_frames = 0;
  EXPECT_THROW(BlendTransition(&edge, 4, bad), Error);
}

// The largest change of any joint rotation (rotation angle) or of the root between two frames.
double Step(const Motion& m, int f) {
  double worst = (m.root_positions[f + 1] - m.root_positions[f]).norm();
  for (int j = 0; j < kJointCount; ++j) {
    worst = std::max(
        worst, 2.0 * Log(Canonical(m.Rotation(f + 1, j) * m.Rotation(f, j).conjugate())).norm());
  }
  return worst;
}

TEST(MotionInertialize, ContinuesTheOutgoingPoseAndVelocityAndDecays) {
  const Motion original = Spliced(30, 120);
  Motion m = original;
  Inertialize(&m, 30, 120, 6.0);
  // Before the junction nothing changes.
  for (int f = 0; f < 30; ++f) {
    EXPECT_EQ(m.root_positions[f], original.root_positions[f]) << f;
    for (int j = 0; j < kJointCount; ++j) {
      EXPECT_EQ(m.Rotation(f, j).coeffs(), original.Rotation(f, j).coeffs()) << f;
    }
  }
  // At the junction: the outgoing motion extrapolated one frame (position and velocity go on).
  const Eigen::Vector3d extrapolated =
      2.0 * original.root_positions[29] - original.root_positions[28];
  EXPECT_LT((m.root_positions[30] - extrapolated).norm(), 1e-9);
  const Eigen::Quaterniond q28 = original.Rotation(28, 5), q29 = original.Rotation(29, 5);
  const Eigen::Quaterniond q30 = Canonical(q29 * q28.conjugate()) * q29;
  EXPECT_GT(std::abs(m.Rotation(30, 5).dot(q30)), 1.0 - 1e-9);
  // The jump is gone: no step near the junction is larger than the motions' own steps.
  double own = 0.0;
  for (int f = 0; f + 1 < 120; ++f) {
    if (f != 29) own = std::max(own, Step(original, f));
  }
  EXPECT_GT(Step(original, 29), 3.0 * own);  // the splice did jump
  EXPECT_LE(Step(m, 29), own * 1.05);        // the junction's step is an outgoing one
  for (int f = 26; f < 40; ++f) EXPECT_LE(Step(m, f), 2.0 * own) << f;
  // Eight half-lives on, the offset has all but vanished.
  EXPECT_LT((m.root_positions[30 + 48] - original.root_positions[30 + 48]).norm(), 0.01);
  for (const auto& q : m.local_rotations) EXPECT_NEAR(q.norm(), 1.0, 1e-9);
}

TEST(MotionInertialize, StopsAtTheEndAndRejectsBadSettings) {
  const Motion original = Spliced(30, 80);
  Motion m = original;
  Inertialize(&m, 30, 40, 6.0);
  for (int f = 40; f < 80; ++f) EXPECT_EQ(m.root_positions[f], original.root_positions[f]) << f;
  EXPECT_THROW(Inertialize(&m, 30, 80, 0.0), Error);
  EXPECT_THROW(Inertialize(&m, 30, 81, 6.0), Error);
  EXPECT_THROW(Inertialize(&m, 80, 80, 6.0), Error);
  Motion short_one = original;
  Inertialize(&short_one, 1, 80, 6.0);  // one frame before: nothing to extrapolate from
  EXPECT_EQ(short_one.root_positions, original.root_positions);
}

}  // namespace
}  // namespace choreo::motion
