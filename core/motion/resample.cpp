#include "core/motion/resample.h"

#include <array>
#include <cmath>

#include "core/error.h"
#include "core/motion/quaternion.h"
#include "core/motion/spline.h"

namespace choreo::motion {

namespace {

// Samples a motion's splines as PositionSpline and RotationSpline do, bit for bit (the same
// tangent and Hermite functions on the same values), but computes each key's tangents and each
// key interval's Hermite terms once, not once per sample: when times come in order, as in
// resampling, those were most of the cost (two RelativeLogs per tangent, two Exps and a Log per
// interval and joint).
class SplineSampler {
 public:
  explicit SplineSampler(const Motion& motion) : motion_(motion), n_(motion.FrameCount()) {
    Require(n_ > 0, ErrorKind::kInvalidInput, "cannot sample a motion without frames");
  }

  void Sample(double time, Eigen::Vector3d* root, Eigen::Quaterniond* rotations) {
    int i;
    double s;
    LocateKey(n_, time, &i, &s);
    if (s == 0.0) {  // a key: the splines return it unchanged
      *root = motion_.root_positions[i];
      for (int j = 0; j < kJointCount; ++j) rotations[j] = motion_.Rotation(i, j);
      return;
    }
    EnterInterval(i);
    *root = Hermite(motion_.root_positions[i], start_.position, motion_.root_positions[i + 1],
                    end_.position, s);
    for (int j = 0; j < kJointCount; ++j) rotations[j] = QuaternionHermiteAt(terms_[j], s);
  }

 private:
  struct KeyTangents {
    Eigen::Vector3d position;
    std::array<Eigen::Vector3d, kJointCount> rotation;
  };

  KeyTangents TangentsAt(int key) const {
    KeyTangents t;
    t.position = PositionTangent(motion_.root_positions.data(), n_, key);
    for (int j = 0; j < kJointCount; ++j) {
      t.rotation[j] = RotationTangent(&motion_.local_rotations[j], n_, key, kJointCount);
    }
    return t;
  }

  // Interval [i, i + 1]; the next interval reuses this one's end tangents.
  void EnterInterval(int i) {
    if (i == interval_) return;
    start_ = interval_ >= 0 && i == interval_ + 1 ? end_ : TangentsAt(i);
    end_ = TangentsAt(i + 1);
    for (int j = 0; j < kJointCount; ++j) {
      const Eigen::Quaterniond& a = motion_.Rotation(i, j);
      const Eigen::Quaterniond b = SameHemisphere(motion_.Rotation(i + 1, j), a);
      terms_[j] = QuaternionHermiteTerms(a, start_.rotation[j], b, end_.rotation[j]);
    }
    interval_ = i;
  }

  const Motion& motion_;
  const int n_;
  int interval_ = -1;  // the key interval of start_, end_ and terms_; -1 before the first
  KeyTangents start_, end_;
  std::array<HermiteTerms, kJointCount> terms_;
};

}  // namespace

void SamplePose(const Motion& motion, double time, Eigen::Vector3d* root,
                Eigen::Quaterniond* rotations) {
  SplineSampler(motion).Sample(time, root, rotations);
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
  SplineSampler sampler(motion);
  for (int k = 0; k < dst_length; ++k) {
    // Integer arithmetic first: equal lengths give exactly the source frames.
    const double time = dst_length == 1
                            ? first
                            : first + double(std::int64_t(k) * (src_length - 1)) / (dst_length - 1);
    sampler.Sample(time, &out.root_positions[k], &out.Rotation(k, 0));
  }
  return out;
}

Motion ResampleAt(const Motion& motion, const std::vector<double>& times) {
  const double last = motion.FrameCount() - 1;
  for (const double t : times) {
    Require(std::isfinite(t) && t >= 0 && t <= last, ErrorKind::kInvalidInput,
            "resample: source time " + std::to_string(t) + " is outside a motion of " +
                std::to_string(motion.FrameCount()) + " frames");
  }
  Motion out;
  out.fps = motion.fps;
  out.Resize(int(times.size()));
  SplineSampler sampler(motion);
  for (std::size_t k = 0; k < times.size(); ++k) {
    sampler.Sample(times[k], &out.root_positions[k], &out.Rotation(int(k), 0));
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
  SplineSampler sampler(motion);
  for (int k = 0; k < out.FrameCount(); ++k) {
    sampler.Sample(k * motion.fps / fps, &out.root_positions[k], &out.Rotation(k, 0));
  }
  return out;
}

}  // namespace choreo::motion
