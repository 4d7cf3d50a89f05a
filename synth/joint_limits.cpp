#include "synth/joint_limits.h"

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
  const auto& offsets = RestOffsets();
  auto report = [&](int frame, int joint, const char* measure, double value, double limit) {
    if (out.size() < max_reports) out.push_back({frame, joint, measure, value, limit});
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
      const double outward = side == 0 ? 1.0 : -1.0;  // +x is the left side
      // Knee: flexion between thigh and shin, about its hinge (+x), never backwards.
      const Eigen::Vector3d thigh = positions.At(f, knee) - positions.At(f, hip);
      const Eigen::Vector3d shin = positions.At(f, ankle) - positions.At(f, knee);
      const double flexion = AngleBetweenDeg(thigh, shin);
      if (flexion > limits.knee_max_deg)
        report(f, knee, "knee flexion", flexion, limits.knee_max_deg);
      const Eigen::Quaterniond& kq = m.Rotation(f, knee);
      if (AngleDeg(kq) > 10.0) {
        const double off = AxisDeviationDeg(kq, Eigen::Vector3d::UnitX());
        if (off > limits.hinge_off_axis_deg)
          report(f, knee, "knee off its hinge", off, limits.hinge_off_axis_deg);
      }
      // Hip: the thigh's direction in the pelvis frame, and the twist about the thigh.
      const Eigen::Quaterniond& hq = m.Rotation(f, hip);
      const Eigen::Vector3d rest_thigh = offsets[knee].normalized();
      const Eigen::Vector3d t = hq * rest_thigh;
      const double hip_flexion = HipFlexionDeg(hip, hq);
      if (hip_flexion > limits.hip_flexion_deg)
        report(f, hip, "hip flexion", hip_flexion, limits.hip_flexion_deg);
      if (-hip_flexion > limits.hip_extension_deg)
        report(f, hip, "hip extension", -hip_flexion, limits.hip_extension_deg);
      const double abduction = (std::asin(std::clamp(outward * t.x(), -1.0, 1.0)) -
                                std::asin(std::clamp(outward * rest_thigh.x(), -1.0, 1.0))) *
                               kToDegrees;
      if (abduction > limits.hip_abduction_deg)
        report(f, hip, "hip abduction", abduction, limits.hip_abduction_deg);
      if (-abduction > limits.hip_adduction_deg)
        report(f, hip, "hip adduction", -abduction, limits.hip_adduction_deg);
      const double twist = std::abs(HipTwistDeg(hip, hq));
      if (twist > limits.hip_twist_deg) report(f, hip, "hip twist", twist, limits.hip_twist_deg);
    }
    for (int side = 0; side < 2; ++side) {
      const int shoulder = side == 0 ? kLeftShoulder : kRightShoulder;
      const int elbow = side == 0 ? kLeftElbow : kRightElbow;
      const int wrist = side == 0 ? kLeftWrist : kRightWrist;
      const Eigen::Vector3d upper = positions.At(f, elbow) - positions.At(f, shoulder);
      const Eigen::Vector3d fore = positions.At(f, wrist) - positions.At(f, elbow);
      const double flexion = AngleBetweenDeg(upper, fore);
      if (flexion > limits.elbow_max_deg)
        report(f, elbow, "elbow flexion", flexion, limits.elbow_max_deg);
      // The left elbow flexes about its local -y, the right about +y (forearm forward, palm down).
      const Eigen::Quaterniond& eq = m.Rotation(f, elbow);
      if (AngleDeg(eq) > 10.0) {
        const Eigen::Vector3d hinge(0.0, side == 0 ? -1.0 : 1.0, 0.0);
        const double off = AxisDeviationDeg(eq, hinge);
        if (off > limits.hinge_off_axis_deg)
          report(f, elbow, "elbow off its hinge", off, limits.hinge_off_axis_deg);
      }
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
