// A motion's vital statistics and the problems worth a warning, for `choreo info`: value ranges,
// non-finite values, non-unit quaternions, and bone lengths that differ from choreo's rest
// skeleton. Works on motions that Motion::Validate would refuse.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/motion/motion.h"

namespace choreo::motion {

struct Range {
  double min = 0.0;
  double max = 0.0;
};

struct MotionSummary {
  int frames = 0;
  double fps = 0.0;
  double duration_seconds = 0.0;
  std::array<Range, 3> root;    // x, y, z of the root position, metres (finite values)
  Range joint_height;           // y of every FK joint, metres
  double max_root_speed = 0.0;  // metres per second between consecutive frames
  std::array<double, kJointCount> max_angle{};  // largest rotation angle of each joint, radians
  Range quaternion_norm;
  int non_finite_frames = 0;     // frames with a NaN or infinite value
  int non_unit_quaternions = 0;  // | |q| - 1 | > unit_tolerance
  std::vector<std::string> warnings;
};

struct SummarySettings {
  double unit_tolerance = 1e-3;  // the same tolerance Motion::Validate applies
  double bone_tolerance = 1e-3;  // metres of bone-length difference worth a warning
};

// `bone_lengths`: bone lengths the file states (index 0 unused), or empty.
MotionSummary Summarize(const Motion& motion, const std::vector<double>& bone_lengths = {},
                        const SummarySettings& settings = {});

}  // namespace choreo::motion
