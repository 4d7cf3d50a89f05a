#include "core/motion/forward_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/motion/rotation.h"
#include "storage/hdf5_file.h"
#include "tests/support/motion_refs.h"
#include "tests/support/random_motion.h"
#include "tests/support/test_support.h"

namespace choreo::motion {
namespace {

// The reference motions as the references computed them: poses_aa -> quaternions, trans.
Motion ReferenceMotion(const storage::H5File& refs, const std::string& stem) {
  const std::vector<double> poses = refs.Read<double>("/" + stem + "/poses_aa");
  const std::vector<double> trans = refs.Read<double>("/" + stem + "/trans");
  Motion m;
  m.Resize(static_cast<int>(trans.size() / 3));
  for (int f = 0; f < m.FrameCount(); ++f) {
    m.root_positions[f] = Eigen::Vector3d(trans[3 * f], trans[3 * f + 1], trans[3 * f + 2]);
    for (int j = 0; j < kJointCount; ++j) {
      const double* a = &poses[(std::size_t(f) * kJointCount + j) * 3];
      m.Rotation(f, j) = QuaternionFromAxisAngle(Eigen::Vector3d(a[0], a[1], a[2]));
    }
  }
  return m;
}

TEST(MotionForwardKinematics, MatchesTheReferenceJointsOfFiveRealMotions) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File refs = storage::H5File::OpenReadOnly(testing::MotionRefsPath());
  for (const testing::ReferenceMotion& r : testing::ReferenceMotions()) {
    SCOPED_TRACE(r.stem);
    const Motion m = ReferenceMotion(refs, r.stem);
    ASSERT_EQ(m.FrameCount(), r.frames);
    const std::vector<double> joints = refs.Read<double>("/" + r.stem + "/joints");
    const JointPositions fk = ForwardKinematics(m);
    ASSERT_EQ(fk.xyz.size(), joints.size());
    double worst = 0;
    for (std::size_t i = 0; i < joints.size(); ++i) {
      worst = std::max(worst, std::abs(fk.xyz[i] - joints[i]));
    }
    EXPECT_LT(worst, 1e-5);
    // Quaternions from axis-angle match the reference `quat` (w, x, y, z) up to sign.
    const std::vector<double> quat = refs.Read<double>("/" + r.stem + "/quat");
    for (std::size_t k = 0; k < m.local_rotations.size(); ++k) {
      const Eigen::Quaterniond& q = m.local_rotations[k];
      const double* e = &quat[4 * k];
      const double sign =
          q.w() * e[0] + q.vec().dot(Eigen::Vector3d(e[1], e[2], e[3])) < 0 ? -1 : 1;
      ASSERT_NEAR(sign * q.w(), e[0], 1e-12) << k;
      ASSERT_NEAR(sign * q.x(), e[1], 1e-12) << k;
      ASSERT_NEAR(sign * q.y(), e[2], 1e-12) << k;
      ASSERT_NEAR(sign * q.z(), e[3], 1e-12) << k;
    }
  }
}

TEST(MotionForwardKinematics, ReferenceSkeletonIsOurs) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File refs = storage::H5File::OpenReadOnly(testing::MotionRefsPath());
  const std::vector<double> offsets = refs.Read<double>("/skeleton/offsets");
  const std::vector<std::int64_t> parents = refs.Read<std::int64_t>("/skeleton/parents");
  for (int j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(parents[j], JointParents()[j]);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(offsets[3 * j + k], RestOffsets()[j][k], 1e-12);
  }
}

TEST(MotionForwardKinematics, KeepsBoneLengthsAndAgreesWithThePoseFunction) {
  const Motion m = testing::RandomMotion(500, 17, 3.0);
  const JointPositions fk = ForwardKinematics(m);
  ASSERT_EQ(fk.frames, 500);
  double pose[kJointCount * 3];
  for (int f = 0; f < 500; f += 7) {
    ForwardKinematicsPose(m.root_positions[f], &m.local_rotations[std::size_t(f) * kJointCount],
                          pose);
    for (int j = 0; j < kJointCount; ++j) {
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(fk.Frame(f)[3 * j + k], pose[3 * j + k], 1e-12);
      if (j > 0) {
        const double length = (fk.At(f, j) - fk.At(f, JointParents()[j])).norm();
        EXPECT_NEAR(length, BoneLength(j), 1e-12);
      }
    }
    EXPECT_EQ(fk.At(f, kRoot), m.root_positions[f]);
  }
}

TEST(MotionForwardKinematics, EmptyMotion) {
  Motion m;
  EXPECT_EQ(ForwardKinematics(m).frames, 0);
}

}  // namespace
}  // namespace choreo::motion
