// Two-bone inverse kinematics for an SMPL leg: hip, knee (a hinge about its local x axis) and
// ankle. Given where the ankle must be, which way the knee should point and how the foot should
// be turned, it returns the three local rotations. Closed form: the knee angle from the law of
// cosines on the real (slightly bent) rest bones, the hip from two orthonormal frames.
#pragma once

#include <Eigen/Geometry>

namespace choreo::synth {

enum class Side { kLeft = 0, kRight = 1 };

struct LegIkSettings {
  double min_knee_deg = 0.0;  // the rest pose's knee; straighter would hyperextend
  double max_knee_deg = 135.0;
  double max_ankle_deg = 40.0;  // the foot turns less than asked rather than beyond this
};

struct LegIkInput {
  Side side = Side::kLeft;
  Eigen::Vector3d pelvis_position = Eigen::Vector3d::Zero();            // root joint, world
  Eigen::Quaterniond pelvis_rotation = Eigen::Quaterniond::Identity();  // root, global
  Eigen::Vector3d ankle_target = Eigen::Vector3d::Zero();               // world
  Eigen::Vector3d knee_direction = Eigen::Vector3d::UnitZ();  // world; where the knee points
  Eigen::Quaterniond foot_rotation = Eigen::Quaterniond::Identity();  // ankle joint, global
};

struct LegIkResult {
  Eigen::Quaterniond hip, knee, ankle;  // local rotations of joints 1|2, 4|5, 7|8
  double knee_deg = 0.0;
  bool reached = true;  // false when the target was out of reach (the leg stops short of it)
};

LegIkResult SolveLegIk(const LegIkInput& input, const LegIkSettings& settings = {});

// Hip-to-ankle distance of `side`'s leg with the knee bent by `knee_deg` (the rest pose is 0).
double LegLength(Side side, double knee_deg);
// World position of the hip joint of `side` for a pelvis at `position` turned by `rotation`.
Eigen::Vector3d HipPosition(Side side, const Eigen::Vector3d& position,
                            const Eigen::Quaterniond& rotation);
// The ankle-to-toe vector of `side`'s foot turned by the global foot rotation.
Eigen::Vector3d ToeFromAnkle(Side side, const Eigen::Quaterniond& foot_rotation);
// The ankle-to-heel vector likewise. SMPL has no heel joint: the heel is taken under the ankle,
// as low as the ball (the toe joint), and a third of the ankle-to-ball distance behind it, so a
// flat foot stands on its ball and heel at once.
Eigen::Vector3d HeelFromAnkle(Side side, const Eigen::Quaterniond& foot_rotation);
// The heel-to-ball vector of `side`'s flat, unturned foot (horizontal).
Eigen::Vector3d HeelToBall(Side side);

}  // namespace choreo::synth
