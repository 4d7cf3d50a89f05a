#include "core/motion/forward_kinematics.h"

#include <tbb/parallel_for.h>

namespace choreo::motion {

void ForwardKinematicsPose(const Eigen::Vector3d& root, const Eigen::Quaterniond* rotations,
                           double* xyz_out) {
  const auto& parents = JointParents();
  const auto& offsets = RestOffsets();
  Eigen::Matrix3d global[kJointCount];
  Eigen::Vector3d position[kJointCount];
  global[0] = rotations[0].toRotationMatrix();
  position[0] = root;
  for (int j = 1; j < kJointCount; ++j) {
    const int p = parents[j];
    global[j] = global[p] * rotations[j].toRotationMatrix();
    position[j] = position[p] + global[p] * offsets[j];
  }
  for (int j = 0; j < kJointCount; ++j) {
    xyz_out[3 * j + 0] = position[j].x();
    xyz_out[3 * j + 1] = position[j].y();
    xyz_out[3 * j + 2] = position[j].z();
  }
}

JointPositions ForwardKinematics(const Motion& motion) {
  JointPositions out;
  out.frames = motion.FrameCount();
  out.xyz.resize(std::size_t(out.frames) * kJointCount * 3);
  tbb::parallel_for(tbb::blocked_range<int>(0, out.frames, 256), [&](const auto& range) {
    for (int f = range.begin(); f < range.end(); ++f) {
      ForwardKinematicsPose(motion.root_positions[f],
                            &motion.local_rotations[std::size_t(f) * kJointCount], out.Frame(f));
    }
  });
  return out;
}

}  // namespace choreo::motion
