// Pose alignment and distance for one pair of poses (Eq. 3-6 of the paper, with the corrected
// formulas of docs/architecture.md): Kovar & Gleicher's closed-form rotation about the vertical (y)
// axis plus horizontal translation that best maps pose b onto pose a, uniform joint weights, and
// the remaining Frobenius distance D_pose. The batched all-pairs version is PoseDistanceJob
// (pose_distance.h); this is its exact double-precision reference.
#pragma once

#include <Eigen/Core>

#include "core/motion/motion.h"

namespace choreo::motion {

// T(theta, x0, z0): (x, y, z) -> (x cos t + z sin t + x0, y, -x sin t + z cos t + z0), i.e. a
// rotation by theta about +y followed by a horizontal translation.
struct HorizontalTransform {
  double theta = 0.0;
  double x0 = 0.0;
  double z0 = 0.0;

  Eigen::Vector3d Apply(const Eigen::Vector3d& p) const;
  // The quaternion of the rotation part (about +y by theta).
  Eigen::Quaterniond Rotation() const;
  // T' with T'(p) = this(other(p)).
  HorizontalTransform Compose(const HorizontalTransform& other) const;
  HorizontalTransform Inverse() const;
};

struct PoseAlignment {
  HorizontalTransform transform;  // maps pose b onto pose a
  double distance = 0.0;          // D_pose = || p_a - T p_b ||_F over the 24 joints
};

// `a` and `b` are kJointCount joint positions, xyz interleaved (metres, y up). The positions are
// used as given: choreo measures D_pose on root-relative joints (JointPositions minus the root),
// world positions give the same theta and distance up to the root heights' difference.
PoseAlignment AlignPoses(const double* a, const double* b);
// As AlignPoses over only the `count` joints listed in `joints` (the distance too): e.g. the feet,
// to place a dance where a pose stands.
PoseAlignment AlignJoints(const double* a, const double* b, const int* joints, int count);
// AlignPoses(a, b).distance.
double PoseDistance(const double* a, const double* b);

// Applies `transform` to frames [first, last) of `motion` (last < 0: to the end): the root
// position is mapped by T and the root rotation turned by theta about y, so every FK joint
// position p of those frames becomes T(p).
void ApplyTransform(const HorizontalTransform& transform, Motion* motion, int first = 0,
                    int last = -1);

}  // namespace choreo::motion
