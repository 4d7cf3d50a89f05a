#include "core/motion/motion_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/motion/forward_kinematics.h"

namespace choreo::motion {
namespace {

void Extend(Range* range, double v, bool* first) {
  if (*first) {
    *range = {v, v};
    *first = false;
  } else {
    range->min = std::min(range->min, v);
    range->max = std::max(range->max, v);
  }
}

std::string Fixed(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

}  // namespace

MotionSummary Summarize(const Motion& motion, const std::vector<double>& bone_lengths,
                        const SummarySettings& settings) {
  MotionSummary s;
  s.frames = motion.FrameCount();
  s.fps = motion.fps;
  s.duration_seconds = motion.DurationSeconds();
  if (motion.local_rotations.size() != std::size_t(s.frames) * kJointCount) {
    s.warnings.push_back("rotation count does not match the frame count");
    return s;
  }
  std::array<bool, 3> first_root{true, true, true};
  bool first_norm = true, first_height = true;
  int worst_norm_frame = -1, worst_norm_joint = -1;
  double worst_norm = 1.0;
  Motion finite = motion;  // non-finite frames replaced, so FK can run over the rest
  for (int f = 0; f < s.frames; ++f) {
    bool ok = motion.root_positions[f].allFinite();
    for (int j = 0; j < kJointCount; ++j) {
      const Eigen::Quaterniond& q = motion.Rotation(f, j);
      if (!q.coeffs().allFinite()) {
        ok = false;
        continue;
      }
      const double norm = q.norm();
      Extend(&s.quaternion_norm, norm, &first_norm);
      if (std::abs(norm - 1.0) > settings.unit_tolerance) {
        ++s.non_unit_quaternions;
        if (std::abs(norm - 1.0) > std::abs(worst_norm - 1.0)) {
          worst_norm = norm, worst_norm_frame = f, worst_norm_joint = j;
        }
      }
      if (norm > 0) {
        const Eigen::Quaterniond unit(q.coeffs() / norm);
        const double angle = 2.0 * std::atan2(unit.vec().norm(), std::abs(unit.w()));
        s.max_angle[j] = std::max(s.max_angle[j], angle);
      }
    }
    if (!ok) {
      ++s.non_finite_frames;
      finite.root_positions[f].setZero();
      for (int j = 0; j < kJointCount; ++j) finite.Rotation(f, j) = Eigen::Quaterniond::Identity();
      continue;
    }
    for (int k = 0; k < 3; ++k) Extend(&s.root[k], motion.root_positions[f][k], &first_root[k]);
    if (f > 0 && motion.root_positions[f - 1].allFinite()) {
      s.max_root_speed =
          std::max(s.max_root_speed,
                   (motion.root_positions[f] - motion.root_positions[f - 1]).norm() * motion.fps);
    }
    for (int j = 0; j < kJointCount; ++j) {
      Eigen::Quaterniond& q = finite.Rotation(f, j);
      if (q.norm() > 0) q.normalize();
    }
  }
  const JointPositions joints = ForwardKinematics(finite);
  for (int f = 0; f < s.frames; ++f) {
    if (!motion.root_positions[f].allFinite()) continue;
    for (int j = 0; j < kJointCount; ++j)
      Extend(&s.joint_height, joints.At(f, j).y(), &first_height);
  }

  if (s.frames == 0) s.warnings.push_back("the motion has no frames");
  if (!(std::isfinite(s.fps) && s.fps > 0)) s.warnings.push_back("frame rate is not positive");
  if (s.non_finite_frames > 0) {
    s.warnings.push_back(std::to_string(s.non_finite_frames) +
                         " frames hold NaN or infinite values");
  }
  if (s.non_unit_quaternions > 0) {
    s.warnings.push_back(std::to_string(s.non_unit_quaternions) +
                         " joint rotations are not unit quaternions (worst norm " +
                         Fixed(worst_norm, 6) + ", joint " +
                         std::string(JointNames()[worst_norm_joint]) + " at frame " +
                         std::to_string(worst_norm_frame) + ")");
  }
  if (bone_lengths.size() == std::size_t(kJointCount)) {
    int mismatched = 0;
    double worst = 0.0;
    int worst_joint = 0;
    for (int j = 1; j < kJointCount; ++j) {
      const double difference = std::abs(bone_lengths[j] - BoneLength(j));
      if (!(difference <= settings.bone_tolerance)) ++mismatched;
      if (!(difference <= worst)) worst = difference, worst_joint = j;
    }
    if (mismatched > 0) {
      s.warnings.push_back(std::to_string(mismatched) +
                           " bone lengths differ from choreo's rest skeleton by more "
                           "than " +
                           Fixed(settings.bone_tolerance * 1000, 1) +
                           " mm (worst: " + std::string(JointNames()[worst_joint]) + ", " +
                           Fixed(bone_lengths[worst_joint], 4) + " m vs " +
                           Fixed(BoneLength(worst_joint), 4) + " m); choreo uses its own skeleton");
    }
  }
  return s;
}

}  // namespace choreo::motion
