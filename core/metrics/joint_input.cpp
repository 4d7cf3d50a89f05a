#include "core/metrics/joint_input.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace choreo::metrics {

void CheckJoints(const motion::JointPositions& joints, int min_frames, const std::string& what,
                 const std::string& needed_by) {
  Require(joints.frames >= 0 &&
              joints.xyz.size() == std::size_t(joints.frames) * motion::kJointCount * 3,
          ErrorKind::kInvalidInput,
          what + ": joint positions hold " + std::to_string(joints.xyz.size()) +
              " values, expected frames x 24 joints x 3 = " +
              std::to_string(std::size_t(std::max(joints.frames, 0)) * motion::kJointCount * 3));
  Require(joints.frames >= min_frames, ErrorKind::kInvalidInput,
          what + ": " + std::to_string(joints.frames) + " frames is too short: " + needed_by +
              " needs at least " + std::to_string(min_frames));
  for (std::size_t i = 0; i < joints.xyz.size(); ++i) {
    if (!std::isfinite(joints.xyz[i])) {
      const std::size_t frame = i / (motion::kJointCount * 3);
      const std::size_t joint = (i / 3) % motion::kJointCount;
      throw Error(ErrorKind::kInvalidInput, what + ": joint " + std::to_string(joint) +
                                                " at frame " + std::to_string(frame) +
                                                " is NaN or infinite");
    }
  }
}

motion::JointPositions ZeroStart(const motion::JointPositions& joints) {
  motion::JointPositions out = joints;
  if (joints.frames == 0) return out;
  const double origin[3] = {joints.xyz[0], joints.xyz[1], joints.xyz[2]};
  for (std::size_t i = 0; i < out.xyz.size(); ++i) out.xyz[i] -= origin[i % 3];
  return out;
}

motion::JointPositions CropFrames(const motion::JointPositions& joints, int max_frames) {
  if (max_frames <= 0 || joints.frames <= max_frames) return joints;
  motion::JointPositions out;
  out.frames = max_frames;
  out.xyz.assign(joints.xyz.begin(),
                 joints.xyz.begin() + std::ptrdiff_t(max_frames) * motion::kJointCount * 3);
  return out;
}

}  // namespace choreo::metrics
