#include "core/motion/spline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/motion/quaternion.h"
#include "core/util/random.h"
#include "tests/support/random_motion.h"

namespace choreo::motion {
namespace {

// Body-frame velocity q^-1 q' (Log units) by a central difference.
Eigen::Vector3d BodyVelocity(const std::function<Eigen::Quaterniond(double)>& q, double t,
                             double h = 1e-6) {
  const Eigen::Quaterniond at = q(t);
  return (Log(Canonical(at.conjugate() * q(t + h))) - Log(Canonical(at.conjugate() * q(t - h)))) /
         (2 * h);
}

double Angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

TEST(MotionSpline, HermiteMatchesItsEndConditions) {
  const Eigen::Vector3d p0(1, 2, 3), m0(-1, 0.5, 2), p1(0, -1, 4), m1(3, 1, -2);
  EXPECT_EQ(Hermite(p0, m0, p1, m1, 0.0), p0);
  EXPECT_LT((Hermite(p0, m0, p1, m1, 1.0) - p1).norm(), 1e-15);
  const double h = 1e-6;
  EXPECT_LT(((Hermite(p0, m0, p1, m1, h) - Hermite(p0, m0, p1, m1, -h)) / (2 * h) - m0).norm(),
            1e-8);
  EXPECT_LT(
      ((Hermite(p0, m0, p1, m1, 1 + h) - Hermite(p0, m0, p1, m1, 1 - h)) / (2 * h) - m1).norm(),
      1e-8);
}

TEST(MotionSpline, QuaternionHermiteMatchesItsEndConditions) {
  util::Random rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Quaterniond a = testing::RandomRotation(rng), b = testing::RandomRotation(rng);
    const Eigen::Vector3d wa(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    const Eigen::Vector3d wb(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    const auto q = [&](double s) { return QuaternionHermite(a, wa, b, wb, s); };
    EXPECT_LT(Angle(q(0), a), 1e-12);
    EXPECT_LT(Angle(q(1), b), 1e-9);
    EXPECT_LT((BodyVelocity(q, 0.0) - wa).norm(), 1e-6);
    EXPECT_LT((BodyVelocity(q, 1.0) - wb).norm(), 1e-6);
    for (double s = 0; s <= 1.0; s += 0.125) EXPECT_NEAR(q(s).norm(), 1.0, 1e-14);
  }
}

TEST(MotionSpline, SplinesPassThroughTheirKeys) {
  const Motion m = testing::RandomMotion(40, 2, 3.0);
  for (int j : {0, 5, 23}) {
    for (int k = 0; k < 40; ++k) {
      EXPECT_EQ(RotationSpline(&m.local_rotations[j], 40, k, kJointCount).coeffs(),
                m.Rotation(k, j).coeffs());
    }
  }
  for (int k = 0; k < 40; ++k) {
    EXPECT_EQ(PositionSpline(m.root_positions.data(), 40, k), m.root_positions[k]);
  }
  // Outside the keys the splines clamp to the end keys.
  EXPECT_EQ(PositionSpline(m.root_positions.data(), 40, -3.0), m.root_positions[0]);
  EXPECT_EQ(PositionSpline(m.root_positions.data(), 40, 99.0), m.root_positions[39]);
  EXPECT_EQ(PositionSpline(m.root_positions.data(), 1, 0.5), m.root_positions[0]);
}

TEST(MotionSpline, AngularVelocityIsContinuousThroughTheKeys) {
  util::Random rng(3);
  std::vector<Eigen::Quaterniond> keys;
  for (int k = 0; k < 12; ++k) keys.push_back(testing::RandomRotation(rng, 1.0));
  // Random signs must not matter.
  for (int k = 0; k < 12; k += 3) keys[k] = Eigen::Quaterniond(-keys[k].coeffs());
  const auto q = [&](double t) { return RotationSpline(keys.data(), 12, t); };
  for (int k = 1; k < 11; ++k) {
    const double h = 1e-5;
    // One-sided velocities from the left and from the right interval agree at the key...
    const Eigen::Vector3d left = Log(Canonical(q(k - h).conjugate() * q(k))) / h;
    const Eigen::Vector3d right = Log(Canonical(q(k).conjugate() * q(k + h))) / h;
    EXPECT_LT((left - right).norm(), 1e-3) << k;
    // ...and equal the finite-difference tangent.
    EXPECT_LT((right - RotationTangent(keys.data(), 12, k)).norm(), 1e-3) << k;
  }
  for (double t = 0; t <= 11; t += 0.07) EXPECT_NEAR(q(t).norm(), 1.0, 1e-14);
}

TEST(MotionSpline, TangentsAreCentralDifferences) {
  // Rotations about one axis commute, so the tangent of exp(k^2 c) at key k is exactly 2 k c, and
  // of points k^2 c likewise; the ends are one-sided.
  const Eigen::Vector3d c(0.01, -0.02, 0.015);
  std::vector<Eigen::Quaterniond> rotations;
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 6; ++k)
    rotations.push_back(Exp(double(k * k) * c)), points.push_back(k * k * c);
  for (int k = 1; k < 5; ++k) {
    EXPECT_LT((RotationTangent(rotations.data(), 6, k) - 2.0 * k * c).norm(), 1e-15) << k;
    EXPECT_LT((PositionTangent(points.data(), 6, k) - 2.0 * k * c).norm(), 1e-15) << k;
  }
  EXPECT_LT((RotationTangent(rotations.data(), 6, 0) - c).norm(), 1e-15);
  EXPECT_LT((RotationTangent(rotations.data(), 6, 5) - 9.0 * c).norm(), 1e-15);
  EXPECT_LT((PositionTangent(points.data(), 6, 5) - 9.0 * c).norm(), 1e-15);
}

TEST(MotionSpline, ReproducesUniformMotionExactly) {
  // Constant velocity and constant angular velocity are cubic-spline fixed points.
  const Eigen::Vector3d v(0.3, -0.1, 0.2), w(0.05, 0.2, -0.1);
  const Eigen::Quaterniond start = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Quaterniond> rotations;
  for (int k = 0; k < 8; ++k) {
    points.push_back(Eigen::Vector3d(1, 2, 3) + k * v);
    rotations.push_back(start * Exp(k * w));
  }
  for (double t = 0; t <= 7; t += 0.1) {
    EXPECT_LT((PositionSpline(points.data(), 8, t) - (Eigen::Vector3d(1, 2, 3) + t * v)).norm(),
              1e-12);
    EXPECT_LT(Angle(RotationSpline(rotations.data(), 8, t), start * Exp(t * w)), 1e-9);
  }
}

// Exp computes sin and cos together so that GCC calls sincos once: glibc's sincos must give
// what separate sin and cos give, bit for bit, or generated dances would change. The calls go
// through volatile pointers so that the reference is not fused into sincos itself.
TEST(MotionSpline, ExpIsBitIdenticalWithSeparateSinAndCos) {
  double (*volatile sin_fn)(double) = std::sin;
  double (*volatile cos_fn)(double) = std::cos;
  util::Random rng(17);
  for (int i = 0; i < 2000000; ++i) {
    // Spline arguments: rotation vectors up to a few radians, many tiny, a few past 2 pi.
    const double scale = i % 4 == 0 ? 1e-3 : i % 50 == 0 ? 20.0 : 4.0;
    const Eigen::Vector3d v(rng.Uniform(-scale, scale), rng.Uniform(-scale, scale),
                            rng.Uniform(-scale, scale));
    const double phi = v.norm();
    const double scale_v = phi < 1e-6 ? 1.0 - phi * phi / 6.0 : sin_fn(phi) / phi;
    const Eigen::Quaterniond want(cos_fn(phi), scale_v * v.x(), scale_v * v.y(), scale_v * v.z());
    ASSERT_EQ(Exp(v).coeffs(), want.coeffs()) << v.transpose();
  }
}

}  // namespace
}  // namespace choreo::motion
