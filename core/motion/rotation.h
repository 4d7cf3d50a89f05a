// Rotation conversions used across choreo. Quaternions are Eigen::Quaterniond (Hamilton product,
// active rotation of column vectors). Axis-angle vectors are SMPL's: direction = axis, norm =
// angle.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace choreo::motion {

// (cos(t/2), sin(t/2) a/t) with t = |a|; not sign-canonicalised (w < 0 when t > pi), like the
// references in ../shared/refs/motion/. Series expansion near t = 0.
Eigen::Quaterniond QuaternionFromAxisAngle(const Eigen::Vector3d& axis_angle);
// The axis-angle vector of `q`, angle in [0, pi] (q and -q give the same result).
Eigen::Vector3d AxisAngleFromQuaternion(const Eigen::Quaterniond& q);

}  // namespace choreo::motion
