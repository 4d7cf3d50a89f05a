#include "core/motion/motion.h"

#include <cmath>

#include "core/error.h"

namespace choreo::motion {

void Motion::Resize(int frames) {
  root_positions.assign(frames, Eigen::Vector3d::Zero());
  local_rotations.assign(std::size_t(frames) * kJointCount, Eigen::Quaterniond::Identity());
}

void Motion::Validate(const std::string& what, double unit_tolerance) const {
  Require(std::isfinite(fps) && fps > 0, ErrorKind::kInvalidInput,
          what + ": frame rate must be positive, got " + std::to_string(fps));
  Require(local_rotations.size() == root_positions.size() * kJointCount, ErrorKind::kInvalidInput,
          what + ": " + std::to_string(local_rotations.size()) + " joint rotations for " +
              std::to_string(root_positions.size()) + " frames of a 24-joint skeleton");
  // Every value of every motion the indexer reads: messages are built only on failure.
  for (int f = 0; f < FrameCount(); ++f) {
    Require(root_positions[f].allFinite(), ErrorKind::kInvalidInput, [&] {
      return what + ": root position of frame " + std::to_string(f) + " is NaN or infinite";
    });
    for (int j = 0; j < kJointCount; ++j) {
      const Eigen::Quaterniond& q = Rotation(f, j);
      Require(q.coeffs().allFinite(), ErrorKind::kInvalidInput, [&] {
        return what + ": rotation of joint " + std::to_string(j) + " at frame " +
               std::to_string(f) + " is NaN or infinite";
      });
      Require(std::abs(q.norm() - 1.0) <= unit_tolerance, ErrorKind::kInvalidInput, [&] {
        return what + ": rotation of joint " + std::to_string(j) + " at frame " +
               std::to_string(f) + " is not a unit quaternion (norm " + std::to_string(q.norm()) +
               ")";
      });
    }
  }
}

}  // namespace choreo::motion
