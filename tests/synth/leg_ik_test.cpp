// Leg IK: the ankle lands exactly on reachable targets, the knee bends forward within its
// range, the foot takes the asked orientation, and out-of-reach targets are reported.
#include "synth/leg_ik.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/motion/forward_kinematics.h"

namespace choreo::synth {
namespace {

using namespace motion;

// FK of a pose with only the legs (and root) set.
std::array<Eigen::Vector3d, kJointCount> Positions(const LegIkInput& in, const LegIkResult& left,
                                                   const LegIkResult& right) {
  Eigen::Quaterniond r[kJointCount];
  for (auto& q : r) q.setIdentity();
  r[kRoot] = in.pelvis_rotation;
  r[kLeftHip] = left.hip, r[kLeftKnee] = left.knee, r[kLeftAnkle] = left.ankle;
  r[kRightHip] = right.hip, r[kRightKnee] = right.knee, r[kRightAnkle] = right.ankle;
  double xyz[kJointCount * 3];
  ForwardKinematicsPose(in.pelvis_position, r, xyz);
  std::array<Eigen::Vector3d, kJointCount> p;
  for (int j = 0; j < kJointCount; ++j)
    p[j] = Eigen::Vector3d(xyz[3 * j], xyz[3 * j + 1], xyz[3 * j + 2]);
  return p;
}

TEST(SynthLegIk, ReachesTargetsAndBendsTheKneeForward) {
  const Eigen::Quaterniond pelvis(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d forward = pelvis * Eigen::Vector3d::UnitZ();
  int reached = 0;
  for (double drop : {0.02, 0.1, 0.25}) {
    for (double step : {-0.2, 0.0, 0.3}) {
      LegIkInput in;
      in.pelvis_position = Eigen::Vector3d(0.1, 0.9 - drop, 0.2);
      in.pelvis_rotation = pelvis;
      in.knee_direction = forward;
      in.foot_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()));
      in.side = Side::kLeft;
      in.ankle_target = HipPosition(Side::kLeft, in.pelvis_position, pelvis) +
                        Eigen::Vector3d(0.02, -0.8 + drop, 0.0) + step * forward;
      const LegIkResult left = SolveLegIk(in);
      LegIkInput right_in = in;
      right_in.side = Side::kRight;
      right_in.ankle_target = HipPosition(Side::kRight, in.pelvis_position, pelvis) +
                              Eigen::Vector3d(-0.02, -0.8 + drop, 0.0);
      const LegIkResult right = SolveLegIk(right_in);
      const auto p = Positions(in, left, right);
      if (!left.reached) continue;
      ++reached;
      SCOPED_TRACE("drop " + std::to_string(drop) + " step " + std::to_string(step));
      EXPECT_LT((p[kLeftAnkle] - in.ankle_target).norm(), 1e-9);
      EXPECT_GE(left.knee_deg, 0.0);
      EXPECT_LE(left.knee_deg, 135.0);
      // The knee sits in front of the hip-ankle line.
      const Eigen::Vector3d hip = p[kLeftHip], ankle = p[kLeftAnkle];
      const Eigen::Vector3d axis = (ankle - hip).normalized();
      const Eigen::Vector3d knee = p[kLeftKnee] - hip;
      const Eigen::Vector3d off_line = knee - knee.dot(axis) * axis;
      if (left.knee_deg > 20) {
        EXPECT_GT(off_line.dot(forward), 0.0);
      }
      // The foot is turned as asked (ankle limit permitting).
      const Eigen::Quaterniond foot = pelvis * left.hip * left.knee * left.ankle;
      EXPECT_LT(foot.angularDistance(in.foot_rotation), 40.0 * M_PI / 180 + 1e-9);
    }
  }
  EXPECT_GE(reached, 6);
}

TEST(SynthLegIk, StandingStraightIsTheRestPose) {
  LegIkInput in;
  in.side = Side::kRight;
  in.pelvis_position = Eigen::Vector3d(0, 1, 0);
  in.ankle_target = in.pelvis_position + RestOffsets()[kRightHip] + RestOffsets()[kRightKnee] +
                    RestOffsets()[kRightAnkle];
  const LegIkResult leg = SolveLegIk(in);
  EXPECT_TRUE(leg.reached);
  EXPECT_NEAR(leg.knee_deg, 0.0, 1e-6);
  EXPECT_LT(leg.hip.angularDistance(Eigen::Quaterniond::Identity()), 1e-6);
  EXPECT_LT(leg.ankle.angularDistance(Eigen::Quaterniond::Identity()), 1e-6);
  EXPECT_NEAR(LegLength(Side::kRight, 0.0),
              (RestOffsets()[kRightKnee] + RestOffsets()[kRightAnkle]).norm(), 1e-12);
}

TEST(SynthLegIk, ReportsTargetsOutOfReach) {
  LegIkInput in;
  in.pelvis_position = Eigen::Vector3d(0, 1.2, 0);
  in.ankle_target = Eigen::Vector3d(0.06, 0.0, 0.0);  // 1.1 m below the hip: too far
  const LegIkResult far = SolveLegIk(in);
  EXPECT_FALSE(far.reached);
  EXPECT_NEAR(far.knee_deg, 0.0, 1e-9);  // straight, pointing at the target
  in.ankle_target = HipPosition(Side::kLeft, in.pelvis_position, in.pelvis_rotation) +
                    Eigen::Vector3d(0, -0.05, 0);
  const LegIkResult near = SolveLegIk(in);
  EXPECT_FALSE(near.reached);
  EXPECT_NEAR(near.knee_deg, 135.0, 1e-9);
  EXPECT_LT(LegLength(Side::kLeft, 90.0), LegLength(Side::kLeft, 0.0));
}

}  // namespace
}  // namespace choreo::synth
