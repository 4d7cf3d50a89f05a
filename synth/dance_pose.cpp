#include "synth/dance_pose.h"

#include <algorithm>
#include <cmath>

namespace choreo::synth {
namespace {

constexpr double kDegrees = M_PI / 180.0;

void ArmToChannels(const Arm& a, double* c) {
  c[0] = a.collar, c[1] = a.raise, c[2] = a.forward, c[3] = a.twist, c[4] = a.elbow;
  c[5] = a.wrist_flex, c[6] = a.wrist_side;
}

Arm ArmFromChannels(const double* c) {
  Arm a;
  a.collar = c[0], a.raise = c[1], a.forward = c[2], a.twist = c[3], a.elbow = c[4];
  a.wrist_flex = c[5], a.wrist_side = c[6];
  return a;
}

Arm ClampedArm(Arm a) {
  a.collar = std::clamp(a.collar, -10.0, 25.0);
  a.raise = std::clamp(a.raise, -85.0, 85.0);
  a.forward = std::clamp(a.forward, -45.0, 100.0);
  a.twist = std::clamp(a.twist, -70.0, 70.0);
  a.elbow = std::clamp(a.elbow, 0.0, 140.0);
  a.wrist_flex = std::clamp(a.wrist_flex, -50.0, 50.0);
  a.wrist_side = std::clamp(a.wrist_side, -25.0, 25.0);
  return a;
}

}  // namespace

Eigen::Quaterniond RotX(double d) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(d * kDegrees, Eigen::Vector3d::UnitX()));
}
Eigen::Quaterniond RotY(double d) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(d * kDegrees, Eigen::Vector3d::UnitY()));
}
Eigen::Quaterniond RotZ(double d) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(d * kDegrees, Eigen::Vector3d::UnitZ()));
}

PoseChannels ToChannels(const Pose& p) {
  PoseChannels c{};
  const double body[14] = {p.heading,      p.weight,      p.drop,       p.shift_x,    p.shift_z,
                           p.pelvis_pitch, p.pelvis_roll, p.pelvis_yaw, p.spine_bend, p.spine_twist,
                           p.spine_side,   p.neck_bend,   p.neck_twist, p.neck_side};
  std::copy(body, body + 14, c.begin());
  ArmToChannels(p.left, c.data() + 14);
  ArmToChannels(p.right, c.data() + 21);
  return c;
}

Pose FromChannels(const PoseChannels& c) {
  Pose p;
  p.heading = c[0], p.weight = c[1], p.drop = c[2], p.shift_x = c[3], p.shift_z = c[4];
  p.pelvis_pitch = c[5], p.pelvis_roll = c[6], p.pelvis_yaw = c[7];
  p.spine_bend = c[8], p.spine_twist = c[9], p.spine_side = c[10];
  p.neck_bend = c[11], p.neck_twist = c[12], p.neck_side = c[13];
  p.left = ArmFromChannels(c.data() + 14);
  p.right = ArmFromChannels(c.data() + 21);
  return p;
}

Pose Mirrored(const Pose& p) {
  Pose m = p;
  m.heading = -p.heading;
  m.weight = 1.0 - p.weight;
  m.shift_x = -p.shift_x;
  m.pelvis_roll = -p.pelvis_roll, m.pelvis_yaw = -p.pelvis_yaw;
  m.spine_twist = -p.spine_twist, m.spine_side = -p.spine_side;
  m.neck_twist = -p.neck_twist, m.neck_side = -p.neck_side;
  m.left = p.right, m.right = p.left;
  return m;
}

Pose Clamped(const Pose& p) {
  Pose c = p;
  c.weight = std::clamp(p.weight, 0.0, 1.0);
  c.drop = std::clamp(p.drop, -0.03, 0.22);
  c.shift_x = std::clamp(p.shift_x, -0.12, 0.12);
  c.shift_z = std::clamp(p.shift_z, -0.12, 0.12);
  c.pelvis_pitch = std::clamp(p.pelvis_pitch, -15.0, 25.0);
  c.pelvis_roll = std::clamp(p.pelvis_roll, -12.0, 12.0);
  c.pelvis_yaw = std::clamp(p.pelvis_yaw, -30.0, 30.0);
  c.spine_bend = std::clamp(p.spine_bend, -25.0, 45.0);
  c.spine_twist = std::clamp(p.spine_twist, -40.0, 40.0);
  c.spine_side = std::clamp(p.spine_side, -30.0, 30.0);
  c.neck_bend = std::clamp(p.neck_bend, -30.0, 40.0);
  c.neck_twist = std::clamp(p.neck_twist, -50.0, 50.0);
  c.neck_side = std::clamp(p.neck_side, -30.0, 30.0);
  c.left = ClampedArm(p.left);
  c.right = ClampedArm(p.right);
  return c;
}

void PoseRotations(const Pose& p, Eigen::Quaterniond* r) {
  using namespace motion;
  // Torso: twist about y, bend about x (+ forward), side bend about z (+ to the right).
  static constexpr double kSpineShare[3] = {0.4, 0.3, 0.3};
  static constexpr int kSpineJoints[3] = {kBelly, kSpine, kChest};
  for (int i = 0; i < 3; ++i) {
    const double s = kSpineShare[i];
    r[kSpineJoints[i]] = RotY(s * p.spine_twist) * RotX(s * p.spine_bend) * RotZ(s * p.spine_side);
  }
  r[kNeck] = RotY(0.5 * p.neck_twist) * RotX(0.5 * p.neck_bend) * RotZ(0.5 * p.neck_side);
  r[kHead] = RotY(0.5 * p.neck_twist) * RotX(0.5 * p.neck_bend) * RotZ(0.5 * p.neck_side);
  // Arms. The left upper arm points along +x at rest: Rz raises it, Ry swings it forward, Rx
  // twists it. The right arm is the mirror image (M R M with M = diag(-1, 1, 1)).
  const Arm& L = p.left;
  const Arm& R = p.right;
  r[kLeftInnerShoulder] = RotZ(L.collar) * RotY(-0.15 * L.forward);
  r[kRightInnerShoulder] = RotZ(-R.collar) * RotY(0.15 * R.forward);
  r[kLeftShoulder] = RotY(-0.85 * L.forward) * RotZ(L.raise - L.collar) * RotX(L.twist);
  r[kRightShoulder] = RotY(0.85 * R.forward) * RotZ(-(R.raise - R.collar)) * RotX(R.twist);
  // The elbow hinges about the upper arm's y axis: the forearm comes forward with the palm down.
  r[kLeftElbow] = RotY(-L.elbow);
  r[kRightElbow] = RotY(R.elbow);
  r[kLeftWrist] = RotY(-L.wrist_side) * RotZ(-L.wrist_flex);
  r[kRightWrist] = RotY(R.wrist_side) * RotZ(R.wrist_flex);
}

Eigen::Quaterniond PelvisRotation(const Pose& p) {
  return RotY(p.heading + p.pelvis_yaw) * RotX(p.pelvis_pitch) * RotZ(p.pelvis_roll);
}

}  // namespace choreo::synth
