// The joint-limit checker: the rest pose is fine, and each kind of impossible pose is caught.
#include "synth/joint_limits.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/motion/skeleton.h"

namespace choreo::synth {
namespace {

using namespace motion;

Motion OneFrame() {
  Motion m;
  m.Resize(1);
  m.root_positions[0] = Eigen::Vector3d(0, 0.95, 0);
  return m;
}

Eigen::Quaterniond Rot(double degrees, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * M_PI / 180.0, axis.normalized()));
}

bool Flags(const Motion& m, int joint, const std::string& measure) {
  for (const JointLimitViolation& v : FindJointLimitViolations(m)) {
    if (v.joint == joint && v.measure == measure) return true;
  }
  return false;
}

TEST(SynthJointLimits, RestAndOrdinaryPosesPass) {
  Motion m = OneFrame();
  EXPECT_TRUE(FindJointLimitViolations(m).empty());
  m.Rotation(0, kLeftKnee) = Rot(90, Eigen::Vector3d::UnitX());
  m.Rotation(0, kLeftHip) = Rot(-60, Eigen::Vector3d::UnitX());  // thigh forward
  m.Rotation(0, kRightElbow) = Rot(100, Eigen::Vector3d::UnitY());
  m.Rotation(0, kLeftElbow) = Rot(100, -Eigen::Vector3d::UnitY());
  m.Rotation(0, kLeftShoulder) = Rot(-80, Eigen::Vector3d::UnitZ());  // arm down at the side
  m.Rotation(0, kNeck) = Rot(30, Eigen::Vector3d::UnitY());
  const auto violations = FindJointLimitViolations(m);
  EXPECT_TRUE(violations.empty()) << Describe(violations[0]);
}

TEST(SynthJointLimits, HipMeasuresAreTheAnglesOfAKnownRotation) {
  for (const int hip : {kLeftHip, kRightHip}) {
    EXPECT_NEAR(HipFlexionDeg(hip, Eigen::Quaterniond::Identity()), 0.0, 1e-9);
    EXPECT_NEAR(HipFlexionDeg(hip, Rot(-90, Eigen::Vector3d::UnitX())), 90.0, 1e-9);  // forward
    EXPECT_NEAR(HipFlexionDeg(hip, Rot(20, Eigen::Vector3d::UnitX())), -20.0, 1e-9);  // back
    const Eigen::Vector3d thigh = RestOffsets()[hip == kLeftHip ? kLeftKnee : kRightKnee];
    EXPECT_NEAR(HipTwistDeg(hip, Rot(30, thigh)), 30.0, 1e-9);
    EXPECT_NEAR(HipTwistDeg(hip, Rot(-45, thigh)), -45.0, 1e-9);
    EXPECT_NEAR(HipFlexionDeg(hip, Rot(30, thigh)), 0.0, 1e-9);  // a twist does not flex
    // Out to its own side (+x is the left): the rest thigh is a little off vertical, so near.
    const double out = hip == kLeftHip ? 1.0 : -1.0;
    EXPECT_NEAR(HipAbductionDeg(hip, Rot(out * 30, Eigen::Vector3d::UnitZ())), 30.0, 1.0);
    EXPECT_NEAR(HipAbductionDeg(hip, Rot(-out * 20, Eigen::Vector3d::UnitZ())), -20.0, 1.0);
  }
}

TEST(SynthJointLimits, CatchesImpossiblePoses) {
  Motion m = OneFrame();
  m.Rotation(0, kLeftKnee) = Rot(-25, Eigen::Vector3d::UnitX());  // bent backwards
  EXPECT_TRUE(Flags(m, kLeftKnee, "knee off its hinge"));
  m = OneFrame();
  m.Rotation(0, kRightKnee) = Rot(60, Eigen::Vector3d::UnitZ());  // sideways
  EXPECT_TRUE(Flags(m, kRightKnee, "knee off its hinge"));
  m = OneFrame();
  m.Rotation(0, kLeftKnee) = Rot(170, Eigen::Vector3d::UnitX());
  EXPECT_TRUE(Flags(m, kLeftKnee, "knee flexion"));
  m = OneFrame();
  m.Rotation(0, kLeftElbow) = Rot(40, Eigen::Vector3d::UnitY());  // the right arm's direction
  EXPECT_TRUE(Flags(m, kLeftElbow, "elbow off its hinge"));
  m = OneFrame();
  m.Rotation(0, kRightElbow) = Rot(170, Eigen::Vector3d::UnitY());
  EXPECT_TRUE(Flags(m, kRightElbow, "elbow flexion"));
  m = OneFrame();
  m.Rotation(0, kLeftHip) = Rot(-140, Eigen::Vector3d::UnitX());
  EXPECT_TRUE(Flags(m, kLeftHip, "hip flexion"));
  m = OneFrame();
  m.Rotation(0, kLeftHip) = Rot(50, Eigen::Vector3d::UnitX());
  EXPECT_TRUE(Flags(m, kLeftHip, "hip extension"));
  m = OneFrame();
  m.Rotation(0, kLeftHip) = Rot(70, Eigen::Vector3d::UnitZ());  // left leg out to the left
  EXPECT_TRUE(Flags(m, kLeftHip, "hip abduction"));
  m = OneFrame();
  m.Rotation(0, kRightHip) = Rot(60, Eigen::Vector3d::UnitZ());  // right leg across the left
  EXPECT_TRUE(Flags(m, kRightHip, "hip adduction"));
  m = OneFrame();
  m.Rotation(0, kRightHip) = Rot(80, Eigen::Vector3d::UnitY());
  EXPECT_TRUE(Flags(m, kRightHip, "hip twist"));
  m = OneFrame();
  m.Rotation(0, kNeck) = Rot(80, Eigen::Vector3d::UnitY());
  EXPECT_TRUE(Flags(m, kNeck, "total rotation"));
  m = OneFrame();
  m.Rotation(0, kRoot) = Rot(70, Eigen::Vector3d::UnitX());
  EXPECT_TRUE(Flags(m, kRoot, "pelvis tilt"));
  m = OneFrame();
  m.Rotation(0, kRoot) = Rot(170, Eigen::Vector3d::UnitY());  // facing backwards is fine
  EXPECT_TRUE(FindJointLimitViolations(m).empty());
}

TEST(SynthJointLimits, ReportsAtMostTheAskedNumber) {
  Motion m;
  m.Resize(100);
  for (int f = 0; f < 100; ++f) m.Rotation(f, kLeftKnee) = Rot(-30, Eigen::Vector3d::UnitX());
  EXPECT_EQ(FindJointLimitViolations(m, {}, 7).size(), 7u);
  const auto all = FindJointLimitViolations(m, {}, 1000);
  EXPECT_EQ(all.size(), 100u);
  EXPECT_NE(Describe(all[3]).find("frame 3"), std::string::npos);
  EXPECT_NE(Describe(all[3]).find("lknee"), std::string::npos);
}

}  // namespace
}  // namespace choreo::synth
