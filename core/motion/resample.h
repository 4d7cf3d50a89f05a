// Changing a motion's speed by resampling its splines (Sec. III-F): the root by cubic Hermite, the
// joint rotations by the quaternion cubic (spline.h), both through the source frames.
#pragma once

#include <vector>

#include "core/motion/motion.h"

namespace choreo::motion {

// Frames [first, first + src_length) of `motion` resampled to dst_length frames: target frame k
// shows source time first + k (src_length - 1) / (dst_length - 1), so the first and last frames
// map onto each other (segments are beat to beat). The splines run over the whole source motion,
// so tangents at the segment's ends use the frames beside it. dst_length == src_length returns the
// frames unchanged (bit for bit); src_length == 1 repeats the frame. The result keeps
// motion.fps. Throws Error(kInvalidInput) if the range is outside the motion or a length is < 1.
Motion ResampleSegment(const Motion& motion, int first, int src_length, int dst_length);

// `motion` at the fractional source frames `times`: frame k shows source time times[k] (as
// SamplePose, so a whole time gives that frame exactly). For time-warps that are not uniform.
// Throws Error(kInvalidInput) for a time outside [0, frames - 1].
Motion ResampleAt(const Motion& motion, const std::vector<double>& times);

// The whole motion at another frame rate, the same duration: frame k shows source time
// k * motion.fps / fps; the frame count is round((N - 1) fps / motion.fps) + 1.
Motion ResampleFrameRate(const Motion& motion, double fps);

// One interpolated pose at (fractional) source frame `time`, written to `root` and `rotations`
// (kJointCount quaternions).
void SamplePose(const Motion& motion, double time, Eigen::Vector3d* root,
                Eigen::Quaterniond* rotations);

}  // namespace choreo::motion
