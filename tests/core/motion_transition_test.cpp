#include "core/motion/transition.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace choreo::motion
