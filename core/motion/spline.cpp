#include "core/motion/spline.h"

#include <algorithm>
#include <cmath>

#include "core/motion/quaternion.h"

namespace choreo::motion {
namespace {

// log(a^-1 b), the short way.
Eigen::Vector3d RelativeLog(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return Log(Canonical(a.conjugate() * b));
}

}  // namespace

void LocateKey(int count, double t, int* i, double* s) {
  const double clamped = std::clamp(t, 0.0, double(count - 1));
  *i = std::min(static_cast<int>(std::floor(clamped)), count - 1);
  *s = clamped - *i;
}

Eigen::Vector3d Hermite(const Eigen::Vector3d& p0, const Eigen::Vector3d& m0,
                        const Eigen::Vector3d& p1, const Eigen::Vector3d& m1, double s) {
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 +
         (s3 - s2) * m1;
}

HermiteTerms QuaternionHermiteTerms(const Eigen::Quaterniond& a, const Eigen::Vector3d& wa,
                                    const Eigen::Quaterniond& b, const Eigen::Vector3d& wb) {
  HermiteTerms terms;
  terms.a = a;
  terms.w1 = wa / 3.0;
  terms.w3 = wb / 3.0;
  const Eigen::Quaterniond middle = Exp(-terms.w1) * a.conjugate() * b * Exp(-terms.w3);
  terms.w2 = Log(Canonical(middle));
  return terms;
}

Eigen::Quaterniond QuaternionHermiteAt(const HermiteTerms& terms, double s) {
  const double r = 1.0 - s;
  const double b1 = 1.0 - r * r * r, b2 = s * s * (3.0 - 2.0 * s), b3 = s * s * s;
  return (terms.a * Exp(terms.w1 * b1) * Exp(terms.w2 * b2) * Exp(terms.w3 * b3)).normalized();
}

Eigen::Quaterniond QuaternionHermite(const Eigen::Quaterniond& a, const Eigen::Vector3d& wa,
                                     const Eigen::Quaterniond& b, const Eigen::Vector3d& wb,
                                     double s) {
  return QuaternionHermiteAt(QuaternionHermiteTerms(a, wa, b, wb), s);
}

Eigen::Vector3d PositionTangent(const Eigen::Vector3d* keys, int count, int i,
                                std::ptrdiff_t stride) {
  if (count < 2) return Eigen::Vector3d::Zero();
  const auto key = [&](int k) -> const Eigen::Vector3d& { return keys[k * stride]; };
  if (i == 0) return key(1) - key(0);
  if (i == count - 1) return key(i) - key(i - 1);
  return 0.5 * (key(i + 1) - key(i - 1));
}

Eigen::Vector3d RotationTangent(const Eigen::Quaterniond* keys, int count, int i,
                                std::ptrdiff_t stride) {
  if (count < 2) return Eigen::Vector3d::Zero();
  const auto key = [&](int k) -> const Eigen::Quaterniond& { return keys[k * stride]; };
  if (i == 0) return RelativeLog(key(0), key(1));
  if (i == count - 1) return -RelativeLog(key(i), key(i - 1));
  return 0.5 * (RelativeLog(key(i), key(i + 1)) - RelativeLog(key(i), key(i - 1)));
}

Eigen::Vector3d PositionSpline(const Eigen::Vector3d* keys, int count, double t,
                               std::ptrdiff_t stride) {
  int i;
  double s;
  LocateKey(count, t, &i, &s);
  if (s == 0.0) return keys[i * stride];
  return Hermite(keys[i * stride], PositionTangent(keys, count, i, stride), keys[(i + 1) * stride],
                 PositionTangent(keys, count, i + 1, stride), s);
}

Eigen::Quaterniond RotationSpline(const Eigen::Quaterniond* keys, int count, double t,
                                  std::ptrdiff_t stride) {
  int i;
  double s;
  LocateKey(count, t, &i, &s);
  const Eigen::Quaterniond& a = keys[i * stride];
  if (s == 0.0) return a;
  const Eigen::Quaterniond b = SameHemisphere(keys[(i + 1) * stride], a);
  return QuaternionHermite(a, RotationTangent(keys, count, i, stride), b,
                           RotationTangent(keys, count, i + 1, stride), s);
}

}  // namespace choreo::motion
