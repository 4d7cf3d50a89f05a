#include "core/metrics/pfc.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/metrics/joint_input.h"

namespace choreo::metrics {

void PfcSettings::Validate() const {
  Require(std::isfinite(evaluation_fps) && evaluation_fps >= 0 && evaluation_fps <= 1000,
          ErrorKind::kUsage,
          "PFC: evaluation fps must be 0 or in (0, 1000], got " + std::to_string(evaluation_fps));
}

double PhysicalFootContact(const motion::JointPositions& joints, double fps,
                           const PfcSettings& settings) {
  settings.Validate();
  int step = 1;
  if (settings.evaluation_fps > 0) {
    const double ratio = fps / settings.evaluation_fps;
    step = int(std::lround(ratio));
    Require(step >= 1 && std::abs(ratio - step) <= 1e-6, ErrorKind::kInvalidInput,
            "PFC: motion at " + std::to_string(fps) + " fps is not a multiple of " +
                std::to_string(settings.evaluation_fps) + " fps");
  }
  const int frames = (joints.frames + step - 1) / step;
  CheckJoints(joints, (kPfcMinFrames - 1) * step + 1, "joint positions", "PFC");
  const auto at = [&](int t, int joint, int axis) {
    return joints.Frame(t * step)[3 * joint + axis];
  };
  constexpr int kUp = 1;  // y up; EDGE: z

  const int n = frames - 2;
  std::vector<double> accel(std::size_t(n), 0.0);
  double peak = 0.0;
  for (int t = 0; t < n; ++t) {
    double a[3];
    for (int axis = 0; axis < 3; ++axis) {
      a[axis] = at(t + 2, 0, axis) - 2.0 * at(t + 1, 0, axis) + at(t, 0, axis);
    }
    a[kUp] = std::max(a[kUp], 0.0);
    accel[std::size_t(t)] = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    peak = std::max(peak, accel[std::size_t(t)]);
  }
  if (peak == 0.0) return 0.0;

  const int feet[4] = {motion::kLeftAnkle, motion::kLeftToes, motion::kRightAnkle,
                       motion::kRightToes};
  double sum = 0.0;
  for (int t = 0; t < n; ++t) {
    double v[4];
    for (int f = 0; f < 4; ++f) {
      const double dx = at(t + 2, feet[f], 0) - at(t + 1, feet[f], 0);
      const double dz = at(t + 2, feet[f], 2) - at(t + 1, feet[f], 2);
      v[f] = std::sqrt(dx * dx + dz * dz);
    }
    sum += std::min(v[0], v[1]) * std::min(v[2], v[3]) * (accel[std::size_t(t)] / peak);
  }
  return sum / n * 10000.0;
}

}  // namespace choreo::metrics
