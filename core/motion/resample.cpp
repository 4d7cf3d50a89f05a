#include "core/motion/resample.h"

#include <cmath>

#include "core/error.h"
#include "core/motion/spline.h"

namespace choreo::motion {

void SamplePose(const Motion& motion, double time, Eigen::Vector3d* root,
                Eigen::Quaterniond* rotations) {
  const int n = motion.FrameCount();
  Require(n > 0, ErrorKind::kInvalidInput, "cannot sample a motion without frames");
  *root = PositionSpline(motion.root_positions.data(), n, time);
  for (int j = 0; j < kJointCount; ++j) {
    rotations[j] = RotationSpline(&motion.local_rotations[j], n, time, kJointCount);
  }
}

Motion ResampleSegment(const Motion& motion, int first, int src_length, int dst_length) {
  Require(src_length >= 1 && dst_length >= 1, ErrorKind::kInvalidInput,
          "resample: lengths must be at least 1 frame (got " + std::to_string(src_length) + " -> " +
              std::to_string(dst_length) + ")");
  Require(first >= 0 && first + src_length <= motion.FrameCount(), ErrorKind::kInvalidInput,
          "resample: frames [" + std::to_string(first) + ", " + std::to_string(first + src_length) +
              ") are outside a motion of " + std::to_string(motion.FrameCount()) + " frames");
  Motion out;
  out.fps = motion.fps;
  out.Resize(dst_length);
  for (int k = 0; k < dst_length; ++k) {
    // Integer arithmetic first: equal lengths give exactly the source frames.
    const double time = dst_length == 1
                            ? first
                            : first + double(std::int64_t(k) * (src_length - 1)) / (dst_length - 1);
    SamplePose(motion, time, &out.root_positions[k], &out.Rotation(k, 0));
  }
  return out;
}

Motion ResampleFrameRate(const Motion& motion, double fps) {
  Require(std::isfinite(fps) && fps > 0, ErrorKind::kInvalidInput,
          "resample: frame rate must be positive, got " + std::to_string(fps));
  const int n = motion.FrameCount();
  Motion out;
  out.fps = fps;
  if (n == 0) return out;
  const double frames = std::round((n - 1) * fps / motion.fps) + 1;
  Require(frames <= 1e9, ErrorKind::kInvalidInput, "resample: too many frames");
  out.Resize(static_cast<int>(frames));
  for (int k = 0; k < out.FrameCount(); ++k) {
    SamplePose(motion, k * motion.fps / fps, &out.root_positions[k], &out.Rotation(k, 0));
  }
  return out;
}

}  // namespace choreo::motion
