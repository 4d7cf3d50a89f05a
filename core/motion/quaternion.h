// Quaternion operations on Eigen::Quaterniond (Hamilton product, active rotation of column
// vectors, y up; see rotation.h for axis-angle). Products and inverses are Eigen's own
// (a * b, q.conjugate() for unit q); these are the rest choreo needs.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace choreo::motion {

// Rodrigues: R = I + (sin t / t) K + ((1 - cos t) / t^2) K^2, K = skew(a), series near t = 0.
Eigen::Matrix3d RotationMatrixFromAxisAngle(const Eigen::Vector3d& axis_angle);
// The unit quaternion of a rotation matrix (Shepperd's method via Eigen), canonical (w >= 0).
Eigen::Quaterniond QuaternionFromMatrix(const Eigen::Matrix3d& rotation);

// q or -q (the same rotation), whichever has w > 0 (ties broken by the first non-zero of x, y, z).
Eigen::Quaterniond Canonical(const Eigen::Quaterniond& q);
// q or -q, whichever is closer to `reference` (non-negative dot product): keeps a sequence of
// quaternions on one hemisphere so interpolation takes the short way.
Eigen::Quaterniond SameHemisphere(const Eigen::Quaterniond& q, const Eigen::Quaterniond& reference);

// Spherical linear interpolation along the shorter arc; t in [0, 1] gives a..b (or a..-b).
Eigen::Quaterniond Slerp(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double t);

// Logarithm of a unit quaternion as a 3-vector v = (phi) axis with q = (cos phi, sin phi axis),
// phi in [0, pi]; Exp is its inverse, so Exp(Log(q)) == q exactly in sign. |Log(q)| is half the
// rotation angle.
Eigen::Vector3d Log(const Eigen::Quaterniond& q);
Eigen::Quaterniond Exp(const Eigen::Vector3d& v);

// Yaw: the rotation about the vertical (+y) axis. YawRotation(theta) turns +z towards +x by theta,
// the rotation part of HorizontalTransform (pose_alignment.h).
Eigen::Quaterniond YawRotation(double theta);
// The heading of `q`: the angle about +y of q applied to `forward` (default +z, where SMPL faces),
// projected on the floor; atan2(f.x, f.z) in (-pi, pi]. Satisfies
// Yaw(YawRotation(t) * q) = Yaw(q) + t (mod 2 pi). When the forward vector is vertical it falls
// back to the twist of q about y.
double Yaw(const Eigen::Quaterniond& q, const Eigen::Vector3d& forward = Eigen::Vector3d::UnitZ());
// YawRotation(-Yaw(q)) * q: q with its heading removed (facing +z).
Eigen::Quaterniond RemoveYaw(const Eigen::Quaterniond& q);

}  // namespace choreo::motion
