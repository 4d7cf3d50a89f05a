// Cubic splines for motion (Sec. III-F of the paper): a cubic Hermite for the root trajectory and a
// quaternion cubic for joint rotations, both through keys at uniform times 0, 1, ..., n-1 (frames)
// with finite-difference tangents.
//
// The quaternion curve is Kim, Kim & Shin's cumulative cubic Hermite (SIGGRAPH 1995):
//   q(s) = a exp(w1 b1(s)) exp(w2 b2(s)) exp(w3 b3(s)),  b1 = 1-(1-s)^3, b2 = 3s^2-2s^3, b3 = s^3,
//   w1 = wa/3, w3 = wb/3, w2 = log(exp(w1)^-1 a^-1 b exp(w3)^-1),
// which interpolates a and b and has body-frame velocity q^-1 q' = wa at s = 0 and wb at s = 1.
// With the same tangent used on both sides of every key, the angular velocity is continuous (C1)
// through the keys. Velocities are in Log units (quaternion.h): half the angular velocity.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>

namespace choreo::motion {

// p(0) = p0, p(1) = p1, p'(0) = m0, p'(1) = m1.
Eigen::Vector3d Hermite(const Eigen::Vector3d& p0, const Eigen::Vector3d& m0,
                        const Eigen::Vector3d& p1, const Eigen::Vector3d& m1, double s);
// q(0) = a, q(1) = b (up to sign), a^-1 q'(0) = wa, q(1)^-1 q'(1) = wb.
Eigen::Quaterniond QuaternionHermite(const Eigen::Quaterniond& a, const Eigen::Vector3d& wa,
                                     const Eigen::Quaterniond& b, const Eigen::Vector3d& wb,
                                     double s);
// QuaternionHermite in two parts, for many samples in one key interval: the terms fixed by the
// interval's keys and tangents, then the curve at s. QuaternionHermiteAt(QuaternionHermiteTerms(
// a, wa, b, wb), s) is QuaternionHermite(a, wa, b, wb, s) bit for bit (the same expressions).
struct HermiteTerms {
  Eigen::Quaterniond a;
  Eigen::Vector3d w1, w2, w3;
};
HermiteTerms QuaternionHermiteTerms(const Eigen::Quaterniond& a, const Eigen::Vector3d& wa,
                                    const Eigen::Quaterniond& b, const Eigen::Vector3d& wb);
Eigen::Quaterniond QuaternionHermiteAt(const HermiteTerms& terms, double s);

// The key interval [i, i + 1] holding time t (clamped to [0, count - 1]) and the fraction s into
// it; s == 0 at a key.
void LocateKey(int count, double t, int* i, double* s);

// Keys are keys[0], keys[stride], ..., keys[(count - 1) * stride] at times 0 .. count - 1 (a
// stride lets a spline run over one joint of a Motion's frame-major rotations).
// Tangent at key i: the central difference, one-sided at the ends.
Eigen::Vector3d PositionTangent(const Eigen::Vector3d* keys, int count, int i,
                                std::ptrdiff_t stride = 1);
// Body-frame tangent at key i: (log(q_i^-1 q_i+1) - log(q_i^-1 q_i-1)) / 2, one-sided at the ends,
// each relative rotation taken the short way.
Eigen::Vector3d RotationTangent(const Eigen::Quaterniond* keys, int count, int i,
                                std::ptrdiff_t stride = 1);

// The splines at time t in [0, count - 1] (clamped). At integer t they return the key itself.
Eigen::Vector3d PositionSpline(const Eigen::Vector3d* keys, int count, double t,
                               std::ptrdiff_t stride = 1);
Eigen::Quaterniond RotationSpline(const Eigen::Quaterniond* keys, int count, double t,
                                  std::ptrdiff_t stride = 1);

}  // namespace choreo::motion
