#include "core/motion/pose_alignment.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

namespace choreo::motion {

Eigen::Vector3d HorizontalTransform::Apply(const Eigen::Vector3d& p) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {p.x() * c + p.z() * s + x0, p.y(), -p.x() * s + p.z() * c + z0};
}

Eigen::Quaterniond HorizontalTransform::Rotation() const {
  return Eigen::Quaterniond(std::cos(0.5 * theta), 0.0, std::sin(0.5 * theta), 0.0);
}

HorizontalTransform HorizontalTransform::Compose(const HorizontalTransform& other) const {
  // this(other(p)) = R(t1) (R(t2) p + d2) + d1 = R(t1 + t2) p + (R(t1) d2 + d1).
  const Eigen::Vector3d d = Apply(Eigen::Vector3d(other.x0, 0.0, other.z0));
  return {theta + other.theta, d.x(), d.z()};
}

HorizontalTransform HorizontalTransform::Inverse() const {
  // p = R(-t) (q - d).
  const HorizontalTransform rotation{-theta, 0.0, 0.0};
  const Eigen::Vector3d d = rotation.Apply(Eigen::Vector3d(-x0, 0.0, -z0));
  return {-theta, d.x(), d.z()};
}

PoseAlignment AlignJoints(const double* a, const double* b, const int* joints, int count) {
  const double w = 1.0 / count;
  double xa = 0, za = 0, xb = 0, zb = 0;
  for (int k = 0; k < count; ++k) {
    const int j = joints[k];
    xa += a[3 * j], za += a[3 * j + 2], xb += b[3 * j], zb += b[3 * j + 2];
  }
  xa *= w, za *= w, xb *= w, zb *= w;
  // The corrected Eq. 4, on centred coordinates (the same sums, better conditioned).
  double s1 = 0, s2 = 0;
  for (int k = 0; k < count; ++k) {
    const int j = joints[k];
    const double ax = a[3 * j] - xa, az = a[3 * j + 2] - za;
    const double bx = b[3 * j] - xb, bz = b[3 * j + 2] - zb;
    s1 += ax * bx + az * bz;
    s2 += ax * bz - bx * az;
  }
  PoseAlignment result;
  HorizontalTransform& t = result.transform;
  t.theta = std::atan2(s2, s1);
  const double c = std::cos(t.theta), s = std::sin(t.theta);
  t.x0 = xa - xb * c - zb * s;
  t.z0 = za + xb * s - zb * c;
  double squared = 0;
  for (int k = 0; k < count; ++k) {
    const int j = joints[k];
    const double x = b[3 * j], y = b[3 * j + 1], z = b[3 * j + 2];
    const double dx = a[3 * j] - (x * c + z * s + t.x0);
    const double dy = a[3 * j + 1] - y;
    const double dz = a[3 * j + 2] - (-x * s + z * c + t.z0);
    squared += dx * dx + dy * dy + dz * dz;
  }
  result.distance = std::sqrt(squared);
  return result;
}

PoseAlignment AlignPoses(const double* a, const double* b) {
  static const std::array<int, kJointCount> all = [] {
    std::array<int, kJointCount> j{};
    for (int k = 0; k < kJointCount; ++k) j[std::size_t(k)] = k;
    return j;
  }();
  return AlignJoints(a, b, all.data(), kJointCount);
}

double PoseDistance(const double* a, const double* b) {
  return AlignPoses(a, b).distance;
}

void ApplyTransform(const HorizontalTransform& transform, Motion* motion, int first, int last) {
  if (last < 0) last = motion->FrameCount();
  const Eigen::Quaterniond turn = transform.Rotation();
  for (int f = std::max(first, 0); f < std::min(last, motion->FrameCount()); ++f) {
    motion->root_positions[f] = transform.Apply(motion->root_positions[f]);
    motion->Rotation(f, kRoot) = (turn * motion->Rotation(f, kRoot)).normalized();
  }
}

}  // namespace choreo::motion
