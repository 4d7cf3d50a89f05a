#include "core/motion/quaternion.h"

#include <cmath>

namespace choreo::motion {

Eigen::Matrix3d RotationMatrixFromAxisAngle(const Eigen::Vector3d& a) {
  const double t = a.norm();
  Eigen::Matrix3d k;
  k << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  double s, c;  // sin t / t and (1 - cos t) / t^2
  if (t < 1e-6) {
    s = 1.0 - t * t / 6.0;
    c = 0.5 - t * t / 24.0;
  } else {
    s = std::sin(t) / t;
    c = (1.0 - std::cos(t)) / (t * t);
  }
  return Eigen::Matrix3d::Identity() + s * k + c * k * k;
}

Eigen::Quaterniond QuaternionFromMatrix(const Eigen::Matrix3d& rotation) {
  return Canonical(Eigen::Quaterniond(rotation).normalized());
}

Eigen::Quaterniond Canonical(const Eigen::Quaterniond& q) {
  const double c[4] = {q.w(), q.x(), q.y(), q.z()};
  for (double v : c) {
    if (v > 0) return q;
    if (v < 0) return Eigen::Quaterniond(-q.coeffs());
  }
  return q;
}

Eigen::Quaterniond SameHemisphere(const Eigen::Quaterniond& q,
                                  const Eigen::Quaterniond& reference) {
  return q.dot(reference) < 0 ? Eigen::Quaterniond(-q.coeffs()) : q;
}

Eigen::Quaterniond Slerp(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b_in, double t) {
  const Eigen::Quaterniond b = SameHemisphere(b_in, a);
  const double cos_angle = std::min(1.0, a.dot(b));
  if (cos_angle > 1.0 - 1e-12) {  // nearly equal: normalised lerp is exact to round-off
    return Eigen::Quaterniond((1 - t) * a.coeffs() + t * b.coeffs()).normalized();
  }
  const double angle = std::acos(cos_angle);
  const double sa = std::sin(angle);
  const double wa = std::sin((1 - t) * angle) / sa, wb = std::sin(t * angle) / sa;
  return Eigen::Quaterniond(wa * a.coeffs() + wb * b.coeffs());
}

Eigen::Vector3d Log(const Eigen::Quaterniond& q) {
  const double s = q.vec().norm();
  if (s < 1e-12) {
    // Near +-identity: phi ~ 0 (w > 0) or ~ pi (w < 0, axis undefined, any is right).
    return q.w() >= 0 ? Eigen::Vector3d(q.vec() / std::max(q.w(), 1e-300))
                      : Eigen::Vector3d(M_PI, 0.0, 0.0);
  }
  return q.vec() * (std::atan2(s, q.w()) / s);
}

Eigen::Quaterniond Exp(const Eigen::Vector3d& v) {
  const double phi = v.norm();
  // Both unconditionally, so that GCC makes them one sincos call (glibc's sincos gives sin and
  // cos bit for bit: checked on 6e7 arguments, docs/search.md); Exp is the spline's inner loop.
  const double sin_phi = std::sin(phi), cos_phi = std::cos(phi);
  // sin(phi)/phi, with its series near 0.
  const double scale = phi < 1e-6 ? 1.0 - phi * phi / 6.0 : sin_phi / phi;
  return Eigen::Quaterniond(cos_phi, scale * v.x(), scale * v.y(), scale * v.z());
}

Eigen::Quaterniond YawRotation(double theta) {
  return Eigen::Quaterniond(std::cos(0.5 * theta), 0.0, std::sin(0.5 * theta), 0.0);
}

double Yaw(const Eigen::Quaterniond& q, const Eigen::Vector3d& forward) {
  const Eigen::Vector3d f = q * forward;
  const double horizontal = std::hypot(f.x(), f.z());
  if (horizontal > 1e-9 * f.norm()) return std::atan2(f.x(), f.z());
  // Facing straight up or down: the twist about y, relative to the forward vector's own heading.
  return 2.0 * std::atan2(q.y(), q.w()) - std::atan2(forward.x(), forward.z());
}

Eigen::Quaterniond RemoveYaw(const Eigen::Quaterniond& q) {
  return YawRotation(-Yaw(q)) * q;
}

}  // namespace choreo::motion
