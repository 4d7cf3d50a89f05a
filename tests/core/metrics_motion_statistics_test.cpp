// Motion statistics on clips built so that every figure can be worked out by hand: constant
// speeds, a known speed ramp for the percentiles, a bobbing pelvis, a lifted foot, pooling.
#include "core/metrics/motion_statistics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace choreo::metrics {
namespace {

using motion::JointPositions;

// Every joint at its own fixed spot, feet on the floor (y = 0), pelvis at 0.9 m.
JointPositions Standing(int frames) {
  JointPositions joints;
  joints.frames = frames;
  joints.xyz.assign(std::size_t(frames) * motion::kJointCount * 3, 0.0);
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < motion::kJointCount; ++j) {
      double* p = joints.Frame(f) + 3 * j;
      p[0] = 0.1 * j, p[1] = 0.9, p[2] = 0.05 * j;
    }
    for (int j : {motion::kLeftAnkle, motion::kRightAnkle}) joints.Frame(f)[3 * j + 1] = 0.08;
    for (int j : {motion::kLeftToes, motion::kRightToes}) joints.Frame(f)[3 * j + 1] = 0.0;
  }
  return joints;
}

void MoveJoint(JointPositions& joints, int joint, int axis, double offset, int frame) {
  joints.Frame(frame)[3 * joint + axis] += offset;
}

TEST(MetricsMotionStatistics, JointGroupsAreTheSmplJoints) {
  EXPECT_EQ(JointGroupJoints(JointGroup::kPelvis), std::vector<int>({0}));
  EXPECT_EQ(JointGroupJoints(JointGroup::kHands), std::vector<int>({22, 23}));
  EXPECT_EQ(JointGroupJoints(JointGroup::kWrists), std::vector<int>({20, 21}));
  EXPECT_EQ(JointGroupJoints(JointGroup::kFeet), std::vector<int>({10, 11}));
  EXPECT_EQ(JointGroupJoints(JointGroup::kHead), std::vector<int>({15}));
  EXPECT_EQ(JointGroupJoints(JointGroup::kAll).size(), 24u);
  EXPECT_EQ(JointGroupName(JointGroup::kFeet), "feet");
}

TEST(MetricsMotionStatistics, StandingStillIsPlantedAndMotionless) {
  const MotionStatistics s = ComputeMotionStatistics(Standing(120), 60.0);
  EXPECT_EQ(s.clips, 1);
  EXPECT_DOUBLE_EQ(s.seconds, 2.0);
  for (const SpeedDistribution& d : s.speed) {
    EXPECT_EQ(d.mean, 0.0);
    EXPECT_EQ(d.p99, 0.0);
  }
  EXPECT_EQ(s.floor_travel, 0.0);
  EXPECT_NEAR(s.pelvis_height_std, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.foot_contact_share, 1.0);
}

TEST(MetricsMotionStatistics, GlidingBodyHasItsSpeedEverywhereAndNoContact) {
  JointPositions joints = Standing(61);
  for (int f = 0; f < joints.frames; ++f)
    for (int j = 0; j < motion::kJointCount; ++j) MoveJoint(joints, j, 2, 0.025 * f, f);
  const MotionStatistics s = ComputeMotionStatistics(joints, 60.0);  // 1.5 m/s forward
  for (const SpeedDistribution& d : s.speed) {
    EXPECT_NEAR(d.mean, 1.5, 1e-9);
    EXPECT_NEAR(d.p50, 1.5, 1e-6);
    EXPECT_NEAR(d.p99, 1.5, 1e-6);
  }
  EXPECT_NEAR(s.floor_travel, 1.5, 1e-9);
  EXPECT_EQ(s.foot_contact_share, 0.0);  // on the floor but sliding
}

TEST(MetricsMotionStatistics, PercentilesInterpolateLikeNumpy) {
  // The head takes steps of 1, 2, ..., 100 cm at 100 fps: speeds 1..100 m/s.
  JointPositions joints = Standing(101);
  double x = 0.0;
  for (int f = 1; f < joints.frames; ++f) {
    x += 0.01 * f;
    MoveJoint(joints, motion::kHead, 0, x, f);
  }
  const SpeedDistribution head =
      ComputeMotionStatistics(joints, 100.0).speed[int(JointGroup::kHead)];
  EXPECT_NEAR(head.mean, 50.5, 1e-4);
  EXPECT_NEAR(head.p50, 50.5, 1e-4);   // numpy.percentile(1..100, 50)
  EXPECT_NEAR(head.p99, 99.01, 1e-4);  // numpy.percentile(1..100, 99)
  const SpeedDistribution hands =
      ComputeMotionStatistics(joints, 100.0).speed[int(JointGroup::kHands)];
  EXPECT_EQ(hands.p99, 0.0);
}

TEST(MetricsMotionStatistics, PelvisHeightDeviationIsWithinEachClip) {
  // A sine bob of amplitude 5 cm over whole periods: standard deviation 0.05 / sqrt 2.
  JointPositions low = Standing(600), high = Standing(600);
  for (int f = 0; f < 600; ++f) {
    const double bob = 0.05 * std::sin(2.0 * M_PI * f / 60.0);
    MoveJoint(low, motion::kRoot, 1, bob, f);
    MoveJoint(high, motion::kRoot, 1, 0.5 + bob, f);  // a taller dancer: not extra deviation
  }
  MotionStatisticsAccumulator both;
  both.Add(low, 60.0);
  both.Add(high, 60.0);
  const MotionStatistics s = both.Summary();
  EXPECT_EQ(s.clips, 2);
  EXPECT_NEAR(s.pelvis_height_std, 0.05 / std::sqrt(2.0), 1e-6);
  // Up and down only: no floor travel, but the pelvis moves (peak 2 pi 0.05 m/s).
  EXPECT_NEAR(s.floor_travel, 0.0, 1e-12);
  EXPECT_NEAR(s.speed[int(JointGroup::kPelvis)].p99, 2.0 * M_PI * 0.05, 0.01);
}

TEST(MetricsMotionStatistics, ALiftedFootIsNotInContact) {
  JointPositions joints = Standing(100);
  for (int f = 0; f < 100; ++f) {
    MoveJoint(joints, motion::kRightToes, 1, 0.2, f);
    MoveJoint(joints, motion::kRightAnkle, 1, 0.2, f);
  }
  EXPECT_NEAR(ComputeMotionStatistics(joints, 60.0).foot_contact_share, 0.5, 1e-12);
  // The same clip on a floor 1 m up: the floor is found, not assumed at zero.
  for (int f = 0; f < 100; ++f)
    for (int j = 0; j < motion::kJointCount; ++j) MoveJoint(joints, j, 1, 1.0, f);
  EXPECT_NEAR(ComputeMotionStatistics(joints, 60.0).foot_contact_share, 0.5, 1e-12);
}

TEST(MetricsMotionStatistics, ClipsArePooled) {
  JointPositions still = Standing(61), moving = Standing(61);
  for (int f = 0; f < 61; ++f) MoveJoint(moving, motion::kLeftHand, 0, 0.05 * f, f);  // 3 m/s
  MotionStatisticsAccumulator both;
  both.Add(still, 60.0);
  both.Add(moving, 60.0);
  const MotionStatistics s = both.Summary();
  // 240 hand steps in the two clips, 60 of them at 3 m/s.
  EXPECT_NEAR(s.speed[int(JointGroup::kHands)].mean, 3.0 * 60 / 240, 1e-9);
  EXPECT_NEAR(s.seconds, 122.0 / 60.0, 1e-12);
  EXPECT_EQ(MotionStatisticsAccumulator().Summary().clips, 0);
}

TEST(MetricsMotionStatistics, RejectsWhatItCannotMeasure) {
  MotionStatisticsAccumulator a;
  try {
    a.Add(Standing(1), 60.0);
    FAIL() << "one frame accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput);
    EXPECT_NE(std::string(e.what()).find("motion statistics"), std::string::npos) << e.what();
  }
  JointPositions nan = Standing(10);
  nan.xyz[5] = std::nan("");
  EXPECT_THROW(a.Add(nan, 60.0), Error);
  EXPECT_THROW(a.Add(Standing(10), 0.0), Error);
  FootContactSettings bad;
  bad.speed = -1.0;
  try {
    MotionStatisticsAccumulator b(bad);
    FAIL() << "negative contact speed accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
  }
}

}  // namespace
}  // namespace choreo::metrics
