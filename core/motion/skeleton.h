// The SMPL 24-joint skeleton in AIST++ joint order, with one fixed rest skeleton for every dancer
// (the paper's bone-length normalisation). Offsets: EDGE's smpl_offsets table, metres, y up,
// parent-relative; the same table as ../shared/refs/motion/README.txt.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string_view>

namespace choreo::motion {

inline constexpr int kJointCount = 24;

enum Joint : int {
  kRoot = 0,
  kLeftHip,
  kRightHip,
  kBelly,
  kLeftKnee,
  kRightKnee,
  kSpine,
  kLeftAnkle,
  kRightAnkle,
  kChest,
  kLeftToes,
  kRightToes,
  kNeck,
  kLeftInnerShoulder,
  kRightInnerShoulder,
  kHead,
  kLeftShoulder,
  kRightShoulder,
  kLeftElbow,
  kRightElbow,
  kLeftWrist,
  kRightWrist,
  kLeftHand,
  kRightHand,
};

// Joint names as AIST++ manual.py spells them (root, lhip, rhip, belly, ...).
const std::array<std::string_view, kJointCount>& JointNames();
// The SMPL model's own joint names (Pelvis, L_Hip, R_Hip, Spine1, ...), as BVH files use them.
const std::array<std::string_view, kJointCount>& SmplJointNames();
// Parent of each joint; -1 for the root. Parents always precede their children.
const std::array<int, kJointCount>& JointParents();
// Rest offset of each joint from its parent, metres, y up. Offset of the root is zero.
const std::array<Eigen::Vector3d, kJointCount>& RestOffsets();
// |RestOffsets()[j]|: the bone length from joint j's parent to j.
double BoneLength(int joint);
// Index of `name` in JointNames(), or -1.
int FindJoint(std::string_view name);
// Index of `name` in JointNames() or SmplJointNames(), ignoring case, or -1.
int FindJointAnyName(std::string_view name);

}  // namespace choreo::motion
