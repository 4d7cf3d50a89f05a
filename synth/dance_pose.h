// The dancer's pose as a choreographer thinks of it: weight, knee bend, torso and arm angles in
// degrees, with left and right mirror-symmetric (the same Arm values on either side give mirror
// images). Moves key Poses on beats; PoseRotations turns one into SMPL joint rotations of the
// upper body. Legs are not here: they follow the feet by inverse kinematics (leg_ik.h).
//
// Body frame: +x is the dancer's left, +y up, +z forward (SMPL's rest pose).
#pragma once

#include <Eigen/Geometry>
#include <array>

#include "core/motion/skeleton.h"

namespace choreo::synth {

struct Arm {
  double collar = 0.0;    // shrug: raises the shoulder
  double raise = -75.0;   // elevation of the upper arm: -80 down at the side, 0 level, 80 up
  double forward = 10.0;  // swing in the horizontal plane: 0 out to the side, 90 straight ahead
  double twist = 0.0;     // rotation about the upper arm
  double elbow = 15.0;    // flexion, 0 straight .. 140
  double wrist_flex = 0.0;
  double wrist_side = 0.0;
};

struct Pose {
  double heading = 0.0;  // facing, degrees (positive turns towards the dancer's left)
  double weight = 0.5;   // 0 all on the left foot, 1 all on the right
  double drop = 0.0;     // metres the pelvis sinks (knee bend); negative rises
  double shift_x = 0.0;  // pelvis offset in the body frame, metres
  double shift_z = 0.0;
  double pelvis_pitch = 0.0, pelvis_roll = 0.0, pelvis_yaw = 0.0;  // degrees
  double spine_bend = 0.0;   // forward (+) / back, spread over belly, spine and chest
  double spine_twist = 0.0;  // towards the left (+)
  double spine_side = 0.0;   // towards the right (+)
  double neck_bend = 0.0, neck_twist = 0.0, neck_side = 0.0;  // spread over neck and head
  Arm left, right;
};

inline constexpr int kPoseChannels = 14 + 2 * 7;
using PoseChannels = std::array<double, kPoseChannels>;

PoseChannels ToChannels(const Pose& pose);
Pose FromChannels(const PoseChannels& channels);
// The mirror image across the body's sagittal plane (left <-> right).
Pose Mirrored(const Pose& pose);

// Design ranges every Pose is clamped to before it becomes rotations (well inside human limits).
Pose Clamped(const Pose& pose);

// Local rotations of the torso, neck, head and arm joints (joints 3, 6, 9, 12-21) for `pose`.
// Joints it does not own (root, legs, hands, toes) are left as they are in `rotations`.
void PoseRotations(const Pose& pose, Eigen::Quaterniond* rotations /* kJointCount */);

// The pelvis' global rotation for heading + pelvis yaw, pitch and roll (degrees).
Eigen::Quaterniond PelvisRotation(const Pose& pose);

// Elementary rotations in degrees.
Eigen::Quaterniond RotX(double degrees);
Eigen::Quaterniond RotY(double degrees);
Eigen::Quaterniond RotZ(double degrees);

}  // namespace choreo::synth
