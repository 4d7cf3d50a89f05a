#include "core/motion/rotation.h"

#include <cmath>

namespace choreo::motion {

Eigen::Quaterniond QuaternionFromAxisAngle(const Eigen::Vector3d& axis_angle) {
  const double angle = axis_angle.norm();
  const double half = 0.5 * angle;
  // sin(t/2)/t, with its Taylor series where t is tiny.
  const double scale = angle < 1e-6 ? 0.5 - angle * angle / 48.0 : std::sin(half) / angle;
  return Eigen::Quaterniond(std::cos(half), scale * axis_angle.x(), scale * axis_angle.y(),
                            scale * axis_angle.z());
}

Eigen::Vector3d AxisAngleFromQuaternion(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.w() < 0 ? Eigen::Quaterniond(-q_in.coeffs()) : q_in;
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v / std::max(q.w(), 1e-300);
  const double angle = 2.0 * std::atan2(s, q.w());
  return v * (angle / s);
}

}  // namespace choreo::motion
