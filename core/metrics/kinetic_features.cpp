#include "core/metrics/kinetic_features.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/metrics/joint_input.h"

namespace choreo::metrics {

void KineticSettings::Validate() const {
  Require(std::isfinite(fps) && fps > 0 && fps <= 1000, ErrorKind::kUsage,
          "kinetic features: fps must be in (0, 1000], got " + std::to_string(fps));
  Require(sliding_window >= 0 && sliding_window <= 30, ErrorKind::kUsage,
          "kinetic features: sliding window must be 0..30, got " + std::to_string(sliding_window));
}

namespace {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

// Position of one joint at frame t.
inline Vec3 At(const motion::JointPositions& joints, int t, int j) {
  const double* p = joints.Frame(t) + 3 * j;
  return {p[0], p[1], p[2]};
}

// The three features of one joint, following the loops of kinetic.py: frames i = 1..T-1, a window
// of frames m = i-w..i+w clipped to where the differences exist, means over the valid m.
void JointFeatures(const motion::JointPositions& joints, int j, const KineticSettings& s,
                   double* out) {
  const int frames = joints.frames;
  const double frame_time = 1.0 / s.fps;
  const bool fixed = s.acceleration == AccelerationFormula::kCorrected;
  double ke_h = 0, ke_v = 0, ee = 0;
  for (int i = 1; i < frames; ++i) {
    // Velocity: sum of p[m] - p[m-1] for 1 <= m < T.
    Vec3 sum;
    int count = 0;
    for (int m = std::max(1, i - s.sliding_window); m <= std::min(frames - 1, i + s.sliding_window);
         ++m) {
      const Vec3 a = At(joints, m, j), b = At(joints, m - 1, j);
      sum.x += a.x - b.x;
      sum.y += a.y - b.y;
      sum.z += a.z - b.z;
      ++count;
    }
    const double scale = count * frame_time;
    const double vh = std::hypot(sum.x / scale, sum.z / scale);
    const double vv = std::abs(sum.y / scale);
    ke_h += vh * vh;
    ke_v += vv * vv;

    // Acceleration: 1 <= m < T-1.
    Vec3 acc;
    count = 0;
    for (int m = std::max(1, i - s.sliding_window); m <= std::min(frames - 2, i + s.sliding_window);
         ++m) {
      const Vec3 prev = At(joints, m - 1, j), cur = At(joints, m, j), next = At(joints, m + 1, j);
      const Vec3 v2{(next.x - cur.x) / frame_time, (next.y - cur.y) / frame_time,
                    (next.z - cur.z) / frame_time};
      const Vec3 v1 = fixed ? Vec3{(cur.x - prev.x) / frame_time, (cur.y - prev.y) / frame_time,
                                   (cur.z - prev.z) / frame_time}
                            : Vec3{cur.x - prev.x / frame_time, cur.y - prev.y / frame_time,
                                   cur.z - prev.z / frame_time};
      acc.x += (v2.x - v1.x) / frame_time;
      acc.y += (v2.y - v1.y) / frame_time;
      acc.z += (v2.z - v1.z) / frame_time;
      ++count;
    }
    ee += std::sqrt(acc.x * acc.x + acc.y * acc.y + acc.z * acc.z) / count;
  }
  const double n = frames - 1.0;
  out[0] = ke_h / n;
  out[1] = ke_v / n;
  out[2] = ee / n;
}

}  // namespace

KineticFeatureVector KineticFeatures(const motion::JointPositions& joints,
                                     const KineticSettings& settings) {
  settings.Validate();
  CheckJoints(joints, kKineticMinFrames, "joint positions", "the kinetic features");
  KineticFeatureVector features{};
  for (int j = 0; j < motion::kJointCount; ++j) {
    JointFeatures(joints, j, settings, features.data() + 3 * j);
  }
  return features;
}

}  // namespace choreo::metrics
