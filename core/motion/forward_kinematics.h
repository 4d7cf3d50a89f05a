// Forward kinematics over the fixed rest skeleton: R_glob[j] = R_glob[parent] R_local[j],
// p[j] = p[parent] + R_glob[parent] offset[j], p[root] = root position.
#pragma once

#include "core/motion/motion.h"

namespace choreo::motion {

// Joint positions of every frame of `motion`.
JointPositions ForwardKinematics(const Motion& motion);
// The same into `out`, reusing its storage (no allocation when it is already large enough: an
// hour of motion is 124 MB of positions, and first-touching fresh pages costs more than the FK).
void ForwardKinematics(const Motion& motion, JointPositions* out);

// Joint positions of one pose: `rotations` holds kJointCount local rotations.
void ForwardKinematicsPose(const Eigen::Vector3d& root, const Eigen::Quaterniond* rotations,
                           double* xyz_out /* kJointCount * 3 */);

}  // namespace choreo::motion
