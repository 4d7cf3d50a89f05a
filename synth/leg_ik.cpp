#include "synth/leg_ik.h"

#include <algorithm>
#include <cmath>

#include "core/motion/skeleton.h"

namespace choreo::synth {
namespace {

constexpr double kDegrees = M_PI / 180.0;

struct LegBones {
  int hip, knee, ankle, toe;
};
LegBones Bones(Side side) {
  using namespace motion;
  return side == Side::kLeft ? LegBones{kLeftHip, kLeftKnee, kLeftAnkle, kLeftToes}
                             : LegBones{kRightHip, kRightKnee, kRightAnkle, kRightToes};
}

// Hip-to-ankle vector in the hip's frame with the knee bent by `knee` radians about x.
Eigen::Vector3d HipToAnkle(const Eigen::Vector3d& thigh, const Eigen::Vector3d& shin, double knee) {
  return thigh + Eigen::AngleAxisd(knee, Eigen::Vector3d::UnitX()) * shin;
}

// Rotation taking the frame (a, in the plane of a and b) to the frame (c, in the plane of c, d).
Eigen::Matrix3d AlignFrames(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  auto frame = [](const Eigen::Vector3d& axis, const Eigen::Vector3d& hint) {
    Eigen::Matrix3d f;
    const Eigen::Vector3d e1 = axis.normalized();
    Eigen::Vector3d e2 = hint - hint.dot(e1) * e1;
    if (e2.norm() < 1e-6) {  // hint along the axis: any perpendicular will do
      e2 = std::abs(e1.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
      e2 -= e2.dot(e1) * e1;
    }
    e2.normalize();
    f.col(0) = e1, f.col(1) = e2, f.col(2) = e1.cross(e2);
    return f;
  };
  return frame(c, d) * frame(a, b).transpose();
}

}  // namespace

double LegLength(Side side, double knee_deg) {
  const LegBones b = Bones(side);
  const auto& offsets = motion::RestOffsets();
  return HipToAnkle(offsets[b.knee], offsets[b.ankle], knee_deg * kDegrees).norm();
}

Eigen::Vector3d HipPosition(Side side, const Eigen::Vector3d& position,
                            const Eigen::Quaterniond& rotation) {
  return position + rotation * motion::RestOffsets()[Bones(side).hip];
}

Eigen::Vector3d ToeFromAnkle(Side side, const Eigen::Quaterniond& foot_rotation) {
  return foot_rotation * motion::RestOffsets()[Bones(side).toe];
}

Eigen::Vector3d HeelFromAnkle(Side side, const Eigen::Quaterniond& foot_rotation) {
  const Eigen::Vector3d& toe = motion::RestOffsets()[Bones(side).toe];
  return foot_rotation * Eigen::Vector3d(-toe.x() / 3.0, toe.y(), -toe.z() / 3.0);
}

Eigen::Vector3d HeelToBall(Side side) {
  const Eigen::Quaterniond flat = Eigen::Quaterniond::Identity();
  return ToeFromAnkle(side, flat) - HeelFromAnkle(side, flat);
}

LegIkResult SolveLegIk(const LegIkInput& in, const LegIkSettings& settings) {
  const LegBones b = Bones(in.side);
  const auto& offsets = motion::RestOffsets();
  const Eigen::Vector3d& u = offsets[b.knee];   // hip -> knee, hip frame
  const Eigen::Vector3d& v = offsets[b.ankle];  // knee -> ankle, knee frame
  const Eigen::Vector3d hip = HipPosition(in.side, in.pelvis_position, in.pelvis_rotation);
  const Eigen::Vector3d d = in.ankle_target - hip;
  const double distance = d.norm();

  // |u + Rx(k) v|^2 = |u|^2 + |v|^2 + 2 (u_x v_x + A cos k + B sin k): solve for k.
  const double A = u.y() * v.y() + u.z() * v.z();
  const double B = u.z() * v.y() - u.y() * v.z();
  const double C = 0.5 * (distance * distance - u.squaredNorm() - v.squaredNorm()) - u.x() * v.x();
  const double R = std::hypot(A, B);
  const double phi = std::atan2(B, A);
  const double k_min = settings.min_knee_deg * kDegrees;
  const double k_max = settings.max_knee_deg * kDegrees;
  double knee = phi + std::acos(std::clamp(C / R, -1.0, 1.0));
  LegIkResult result;
  if (knee < k_min || knee > k_max) {
    knee = std::clamp(knee, k_min, k_max);
    result.reached = false;
  }
  if (std::abs(HipToAnkle(u, v, knee).norm() - distance) > 1e-6) result.reached = false;

  // Hip: the hip-to-ankle vector goes to d, and the hip's forward axis (the knee's bending side)
  // towards the knee direction.
  const Eigen::Quaterniond knee_rotation(Eigen::AngleAxisd(knee, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d h = u + knee_rotation * v;
  const Eigen::Matrix3d global_hip = AlignFrames(
      h, Eigen::Vector3d::UnitZ(), distance > 1e-9 ? d : Eigen::Vector3d(-Eigen::Vector3d::UnitY()),
      in.knee_direction);
  result.hip = (in.pelvis_rotation.conjugate() * Eigen::Quaterniond(global_hip)).normalized();
  result.knee = knee_rotation;
  result.knee_deg = knee / kDegrees;

  // Ankle: what turns the shin's frame into the requested foot rotation, limited.
  const Eigen::Quaterniond shin_global = in.pelvis_rotation * result.hip * knee_rotation;
  Eigen::Quaterniond ankle = (shin_global.conjugate() * in.foot_rotation).normalized();
  if (ankle.w() < 0) ankle.coeffs() *= -1.0;
  const double angle = 2.0 * std::acos(std::clamp(ankle.w(), -1.0, 1.0));
  const double max_angle = settings.max_ankle_deg * kDegrees;
  if (angle > max_angle) ankle = Eigen::Quaterniond::Identity().slerp(max_angle / angle, ankle);
  result.ankle = ankle;
  return result;
}

}  // namespace choreo::synth
