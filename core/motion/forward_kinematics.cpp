// Forward kinematics by composing quaternions down the joint chain: q_glob[j] = q_glob[parent]
// q_local[j], p[j] = p[parent] + q_glob[parent] offset[j]. Eigen's quaternion product and vector
// rotation are SIMD code; per joint this is ~60 flops against ~90 for the rotation-matrix form,
// and FK of an hour of motion is bound by memory traffic (166 MB of quaternions in, 124 MB of
// positions out; bench_motion has the figures, a structure-of-arrays variant measured slower).
// Frames run in parallel with TBB; each frame's arithmetic does not depend on the partitioning,
// so results are identical at any thread count.
#include "core/motion/forward_kinematics.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace choreo::motion {

void ForwardKinematicsPose(const Eigen::Vector3d& root, const Eigen::Quaterniond* rotations,
                           double* xyz_out) {
  const auto& parents = JointParents();
  const auto& offsets = RestOffsets();
  Eigen::Quaterniond global[kJointCount];
  Eigen::Vector3d position[kJointCount];
  global[0] = rotations[0];
  position[0] = root;
  for (int j = 1; j < kJointCount; ++j) {
    const int p = parents[j];
    global[j] = global[p] * rotations[j];
    position[j] = position[p] + global[p] * offsets[j];
  }
  for (int j = 0; j < kJointCount; ++j) {
    xyz_out[3 * j + 0] = position[j].x();
    xyz_out[3 * j + 1] = position[j].y();
    xyz_out[3 * j + 2] = position[j].z();
  }
}

void ForwardKinematics(const Motion& motion, JointPositions* out) {
  const int frames = motion.FrameCount();
  out->frames = frames;
  out->xyz.resize(std::size_t(frames) * kJointCount * 3);
  tbb::parallel_for(tbb::blocked_range<int>(0, frames, 512), [&](const auto& range) {
    for (int f = range.begin(); f < range.end(); ++f) {
      ForwardKinematicsPose(motion.root_positions[f],
                            &motion.local_rotations[std::size_t(f) * kJointCount], out->Frame(f));
    }
  });
}

JointPositions ForwardKinematics(const Motion& motion) {
  JointPositions out;
  ForwardKinematics(motion, &out);
  return out;
}

}  // namespace choreo::motion
