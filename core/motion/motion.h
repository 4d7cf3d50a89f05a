// Motion: the runtime representation of a dance. A pose is a root position (metres, y up) and the
// local rotation of each of the 24 SMPL joints relative to its parent (joint 0 = global
// orientation), as unit quaternions. Storage formats convert to and from this.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/motion/skeleton.h"

namespace choreo::motion {

struct Motion {
  double fps = 60.0;
  std::vector<Eigen::Vector3d> root_positions;      // [frame]
  std::vector<Eigen::Quaterniond> local_rotations;  // [frame * kJointCount + joint]

  int FrameCount() const { return static_cast<int>(root_positions.size()); }
  double DurationSeconds() const { return fps > 0 ? FrameCount() / fps : 0.0; }
  const Eigen::Quaterniond& Rotation(int frame, int joint) const {
    return local_rotations[static_cast<std::size_t>(frame) * kJointCount + joint];
  }
  Eigen::Quaterniond& Rotation(int frame, int joint) {
    return local_rotations[static_cast<std::size_t>(frame) * kJointCount + joint];
  }
  void Resize(int frames);

  // Throws Error(kInvalidInput) naming `what` (usually the file) if sizes disagree, fps is not
  // positive, or any value is NaN/Inf. Quaternions must be unit within `unit_tolerance`.
  void Validate(const std::string& what, double unit_tolerance = 1e-3) const;
};

// FK joint positions of a whole sequence: [frame][joint][xyz], metres, y up.
struct JointPositions {
  int frames = 0;
  std::vector<double> xyz;  // frames * kJointCount * 3

  const double* Frame(int frame) const { return xyz.data() + std::size_t(frame) * kJointCount * 3; }
  double* Frame(int frame) { return xyz.data() + std::size_t(frame) * kJointCount * 3; }
  Eigen::Vector3d At(int frame, int joint) const {
    const double* p = Frame(frame) + joint * 3;
    return {p[0], p[1], p[2]};
  }
};

}  // namespace choreo::motion
