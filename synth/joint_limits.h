// Human joint limits, and a checker that measures them on any Motion. The measures are
// anatomical and computed from the local rotations and the FK joint positions, independent of
// how the motion was made: knee and elbow flexion between the bones (and that they bend the one
// way a hinge bends), hip flexion / abduction / twist in the pelvis' frame, the total rotation
// of every other joint, and the pelvis' tilt from upright. Ranges follow the usual clinical
// ranges of motion (e.g. AAOS: knee 0-150, elbow 0-150, hip flexion 120, extension 30,
// abduction 45, adduction 30), widened a little for dance.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/motion/motion.h"

namespace choreo::synth {

struct HumanJointLimits {
  double knee_max_deg = 150.0;
  double elbow_max_deg = 150.0;
  double hinge_off_axis_deg = 25.0;  // a knee/elbow rotation this far off its hinge axis is a twist
  double hip_flexion_deg = 125.0, hip_extension_deg = 35.0;
  double hip_abduction_deg = 55.0, hip_adduction_deg = 35.0;
  double hip_twist_deg = 50.0;
  double pelvis_tilt_deg = 45.0;  // from upright (no floor work in the synthetic vocabulary)
  // Largest total rotation of each joint's local rotation; the entries for root, hips, knees
  // and elbows are unused (they have their own measures above).
  std::array<double, motion::kJointCount> max_rotation_deg = {180, 180, 180, 35,  180, 180, 35, 45,
                                                              45,  35,  30,  30,  50,  35,  35, 50,
                                                              165, 165, 180, 180, 75,  75,  30, 30};
};

struct JointLimitViolation {
  int frame = 0;
  int joint = 0;
  std::string measure;  // "knee flexion", "hip twist", "total rotation", ...
  double value_deg = 0.0;
  double limit_deg = 0.0;
};

// Every frame and joint outside `limits` (at most `max_reports` of them).
std::vector<JointLimitViolation> FindJointLimitViolations(const motion::Motion& motion,
                                                          const HumanJointLimits& limits = {},
                                                          std::size_t max_reports = 50);

std::string Describe(const JointLimitViolation& violation);

// The hip's measures that FindJointLimitViolations checks, from the local rotation of hip joint
// `hip` (kLeftHip or kRightHip), in degrees: flexion (+, the thigh forward and up from its rest
// direction in the pelvis' sagittal plane; - is extension), abduction (+, the thigh out to its
// side; - is adduction) and the twist about the thigh. The synthesizer keeps its legs within the
// same limits with them.
double HipFlexionDeg(int hip, const Eigen::Quaterniond& hip_rotation);
double HipAbductionDeg(int hip, const Eigen::Quaterniond& hip_rotation);
double HipTwistDeg(int hip, const Eigen::Quaterniond& hip_rotation);

}  // namespace choreo::synth
