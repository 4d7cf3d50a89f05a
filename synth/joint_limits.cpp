#include "synth/joint_limits.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/motion/forward_kinematics.h"

namespace choreo::synth {
namespace {

constexpr double kToDegrees = 180.0 / M_PI;

double AngleDeg(const Eigen::Quaterniond& q) {
  return 2.0 * std::acos(std::min(1.0, std::abs(q.w()))) * kToDegrees;
}

double AngleBetweenDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * kToDegrees;
}

// Angle (degrees) of the rotation axis of `q` from `axis` (0 = a pure rotation about +axis,
// 180 = about -axis); 0 for (near) identity.
double AxisDeviationDeg(const Eigen::Quaterniond& q_in, const Eigen::Vector3d& axis) {
  const Eigen::Quaterniond q = q_in.w() < 0 ? Eigen::Quaterniond(-q_in.coeffs()) : q_in;
  if (q.vec().norm() < 1e-9) return 0.0;
  return AngleBetweenDeg(q.vec(), axis);
}

// Twist of `q` about `axis` (unit), degrees in [-180, 180] (swing-twist decomposition).
double TwistDeg(const Eigen::Quaterniond& q_in, const Eigen::Vector3d& axis) {
  const Eigen::Quaterniond q = q_in.w() < 0 ? Eigen::Quaterniond(-q_in.coeffs()) : q_in;
  const double along = q.vec().dot(axis);
  return 2.0 * std::atan2(along, q.w()) * kToDegrees;
}

Eigen::Vector3d RestThigh(int hip) {
  return motion::RestOffsets()[hip == motion::kLeftHip ? motion::kLeftKnee : motion::kRightKnee]
      .normalized();
}

}  // namespace

double HipFlexionDeg(int hip, const Eigen::Quaterniond& hip_rotation) {
  const Eigen::Vector3d rest = RestThigh(hip), thigh = hip_rotation * rest;
  return (std::atan2(thigh.z(), -thigh.y()) - std::atan2(rest.z(), -rest.y())) * kToDegrees;
}

double HipAbductionDeg(int hip, const Eigen::Quaterniond& hip_rotation) {
  const Eigen::Vector3d rest = RestThigh(hip), thigh = hip_rotation * rest;
  const double outward = hip == motion::kLeftHip ? 1.0 : -1.0;  // +x is the left side
  return (std::asin(std::clamp(outward * thigh.x(), -1.0, 1.0)) -
          std::asin(std::clamp(outward * rest.x(), -1.0, 1.0))) *
         kToDegrees;
}

double HipTwistDeg(int hip, const Eigen::Quaterniond& hip_rotation) {
  return TwistDeg(hip_rotation, RestThigh(hip));
}

std::string Describe(const JointLimitViolation& v) {
  std::ostringstream s;
  s << "frame " << v.frame << " joint " << motion::JointNames()[v.joint] << ": " << v.measure << " "
    << v.value_deg << " deg outside the limit " << v.limit_deg << " deg";
  return s.str();
}

std::vector<JointLimitViolation> FindJointLimitViolations(const motion::Motion& m,
                                                          const HumanJointLimits& limits,
                                                          std::size_t max_reports) {
  using namespace motion;
  std::vector<JointLimitViolation> out;
  const JointPositions positions = ForwardKinematics(m);
  auto report = [&](int frame, int joint, const std::string& measure, double value, double limit) {
    if (out.size() < max_reports) out.push_back({frame, joint, measure, value, limit});
  };
  // A hinge (knee, elbow) at `joint` between bones from `from` and to `to`: the angle between
  // the bones, and whether its rotation turns about its hinge axis.
  auto hinge = [&](int frame, int from, int joint, int to, const std::string& name, double max_deg,
                   const Eigen::Vector3d& axis) {
    const double flexion = AngleBetweenDeg(positions.At(frame, joint) - positions.At(frame, from),
                                           positions.At(frame, to) - positions.At(frame, joint));
    if (flexion > max_deg) report(frame, joint, name + " flexion", flexion, max_deg);
    const Eigen::Quaterniond& q = m.Rotation(frame, joint);
    if (AngleDeg(q) > 10.0) {
      const double off = AxisDeviationDeg(q, axis);
      if (off > limits.hinge_off_axis_deg)
        report(frame, joint, name + " off its hinge", off, limits.hinge_off_axis_deg);
    }
  };
  for (int f = 0; f < m.FrameCount() && out.size() < max_reports; ++f) {
    const Eigen::Quaterniond& root = m.Rotation(f, kRoot);
    const double tilt = AngleBetweenDeg(root * Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY());
    if (tilt > limits.pelvis_tilt_deg)
      report(f, kRoot, "pelvis tilt", tilt, limits.pelvis_tilt_deg);

    for (int side = 0; side < 2; ++side) {
      const int hip = side == 0 ? kLeftHip : kRightHip;
      const int knee = side == 0 ? kLeftKnee : kRightKnee;
      const int ankle = side == 0 ? kLeftAnkle : kRightAnkle;
      // The knee flexes about its local +x.
      hinge(f, hip, knee, ankle, "knee", limits.knee_max_deg, Eigen::Vector3d::UnitX());
      // Hip: the thigh's direction in the pelvis frame, and the twist about the thigh.
      const Eigen::Quaterniond& hq = m.Rotation(f, hip);
      const double flexion = HipFlexionDeg(hip, hq);
      if (flexion > limits.hip_flexion_deg)
        report(f, hip, "hip flexion", flexion, limits.hip_flexion_deg);
      if (-flexion > limits.hip_extension_deg)
        report(f, hip, "hip extension", -flexion, limits.hip_extension_deg);
      const double abduction = HipAbductionDeg(hip, hq);
      if (abduction > limits.hip_abduction_deg)
        report(f, hip, "hip abduction", abduction, limits.hip_abduction_deg);
      if (-abduction > limits.hip_adduction_deg)
        report(f, hip, "hip adduction", -abduction, limits.hip_adduction_deg);
      const double twist = std::abs(HipTwistDeg(hip, hq));
      if (twist > limits.hip_twist_deg) report(f, hip, "hip twist", twist, limits.hip_twist_deg);
    }
    for (int side = 0; side < 2; ++side) {
      // The left elbow flexes about its local -y, the right about +y (forearm forward, palm down).
      hinge(f, side == 0 ? kLeftShoulder : kRightShoulder, side == 0 ? kLeftElbow : kRightElbow,
            side == 0 ? kLeftWrist : kRightWrist, "elbow", limits.elbow_max_deg,
            Eigen::Vector3d(0.0, side == 0 ? -1.0 : 1.0, 0.0));
    }
    for (int j = 0; j < kJointCount; ++j) {
      switch (j) {
        case kRoot:
        case kLeftHip:
        case kRightHip:
        case kLeftKnee:
        case kRightKnee:
        case kLeftElbow:
        case kRightElbow: continue;
        default: break;
      }
      const double angle = AngleDeg(m.Rotation(f, j));
      if (angle > limits.max_rotation_deg[j])
        report(f, j, "total rotation", angle, limits.max_rotation_deg[j]);
    }
  }
  return out;
}

}  // namespace choreo::synth
