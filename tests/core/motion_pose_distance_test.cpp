#include "core/motion/pose_distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/error.h"
#include "core/motion/forward_kinematics.h"
#include "core/motion/pose_alignment.h"
#include "core/parallel.h"
#include "tests/support/random_motion.h"

namespace choreo::motion {
namespace {

std::vector<float> RandomPoses(int count, std::uint64_t seed, bool root_relative = true) {
  const JointPositions joints = ForwardKinematics(testing::RandomMotion(count, seed, 2.0));
  std::vector<int> frames(count);
  for (int f = 0; f < count; ++f) frames[f] = f;
  return PosesForDistance(joints, frames, root_relative);
}

std::vector<float> RunJob(const std::vector<float>& from, const std::vector<float>& to,
                          PoseKernel kernel = PoseKernel::kAuto) {
  std::vector<float> out(from.size() / kPoseFloats * (to.size() / kPoseFloats), -1.0f);
  PoseDistanceJob job{from, to, out, kernel};
  EXPECT_TRUE(job.Validate());
  job.Run();
  return out;
}

double Reference(const std::vector<float>& from, std::size_t i, const std::vector<float>& to,
                 std::size_t j) {
  double a[kPoseFloats], b[kPoseFloats];
  for (int k = 0; k < kPoseFloats; ++k) {
    a[k] = from[i * kPoseFloats + k], b[k] = to[j * kPoseFloats + k];
  }
  return PoseDistance(a, b);
}

TEST(MotionPoseDistance, BatchedKernelEqualsTheSinglePairFunction) {
  // Sizes that leave partial row and column blocks; world and root-relative poses; every kernel
  // this CPU can run.
  for (PoseKernel kernel : {PoseKernel::kGeneric, PoseKernel::kAvx2, PoseKernel::kAvx512}) {
    if (!PoseKernelAvailable(kernel)) continue;
    SCOPED_TRACE(PoseKernelName(kernel));
    for (bool root_relative : {true, false}) {
      const std::vector<float> from = RandomPoses(131, 1, root_relative);
      const std::vector<float> to = RandomPoses(517, 2, root_relative);
      const std::vector<float> d = RunJob(from, to, kernel);
      double worst = 0;
      for (std::size_t i = 0; i < 131; ++i) {
        for (std::size_t j = 0; j < 517; ++j) {
          worst = std::max(worst, std::abs(d[i * 517 + j] - Reference(from, i, to, j)));
        }
      }
      // Float products over 24 joints: ~1e-6 m against distances of ~1 m.
      EXPECT_LT(worst, 1e-5) << "root_relative " << root_relative;
    }
  }
}

TEST(MotionPoseDistance, NearIdenticalPosesAreExact) {
  std::vector<float> poses = RandomPoses(50, 3);
  // Pose 1 = pose 0 turned and moved: distance 0; pose 2 = pose 0 with one joint nudged 1 mm.
  const HorizontalTransform t{1.2, 3.0, -2.0};
  for (int j = 0; j < kJointCount; ++j) {
    const Eigen::Vector3d p(poses[3 * j], poses[3 * j + 1], poses[3 * j + 2]);
    const Eigen::Vector3d q = t.Apply(p);
    for (int k = 0; k < 3; ++k) poses[kPoseFloats + 3 * j + k] = static_cast<float>(q[k]);
    for (int k = 0; k < 3; ++k) poses[2 * kPoseFloats + 3 * j + k] = poses[3 * j + k];
  }
  poses[2 * kPoseFloats + 3 * 7 + 1] += 0.001f;
  const std::vector<float> d = RunJob(poses, poses);
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(d[i * 50 + i], 0.0f) << i;
    for (int j = 0; j < 50; ++j) {
      EXPECT_NEAR(d[i * 50 + j], Reference(poses, i, poses, j), 1e-5) << i << " " << j;
    }
  }
  EXPECT_NEAR(d[1], Reference(poses, 0, poses, 1), 1e-6);
  EXPECT_NEAR(d[2], 0.001, 1e-6);
}

TEST(MotionPoseDistance, ByteIdenticalAtAnyThreadCountAndBufferAlignment) {
  const std::vector<float> from = RandomPoses(300, 4), to = RandomPoses(700, 5);
  std::vector<float> one, two;
  {
    ThreadLimit limit(1);
    one = RunJob(from, to);
  }
  {
    ThreadLimit limit(2);
    two = RunJob(from, to);
  }
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(float)), 0);
  // An output that starts 1 float past an aligned address: the same bytes.
  std::vector<float> shifted(one.size() + 1);
  PoseDistanceJob{from, to, util::Span<float>(shifted.data() + 1, one.size())}.Run();
  EXPECT_EQ(std::memcmp(one.data(), shifted.data() + 1, one.size() * sizeof(float)), 0);
}

TEST(MotionPoseDistance, ValidateRejectsBadSpans) {
  std::vector<float> from = RandomPoses(3, 6), to = RandomPoses(2, 7);
  std::vector<float> out(6);
  EXPECT_TRUE((PoseDistanceJob{from, to, out}.Validate()));
  std::vector<float> small(5);
  EXPECT_FALSE((PoseDistanceJob{from, to, small}.Validate()));
  EXPECT_FALSE((PoseDistanceJob{util::Span<const float>(from.data(), 71), to, out}.Validate()));
  EXPECT_FALSE(
      (PoseDistanceJob{from, to, util::Span<float>(from.data(), 6)}.Validate()));  // aliasing
  to[5] = std::nanf("");
  EXPECT_FALSE((PoseDistanceJob{from, to, out}.Validate()));
  EXPECT_THROW((PoseDistanceJob{from, to, out}.Run()), Error);
  // Empty sides are valid and write nothing.
  const std::vector<float> finite = RandomPoses(2, 7);
  EXPECT_TRUE((PoseDistanceJob{{}, finite, {}}.Validate()));
}

}  // namespace
}  // namespace choreo::motion
