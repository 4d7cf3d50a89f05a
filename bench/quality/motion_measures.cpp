#include "bench/quality/motion_measures.h"

#include <algorithm>
#include <cmath>

#include "core/motion/skeleton.h"

namespace choreo::bench {
namespace {

int JointIndex(std::string_view name) {
  const auto& names = motion::JointNames();
  return int(std::find(names.begin(), names.end(), name) - names.begin());
}

}  // namespace

MotionMeasures MeasureMotion(const motion::JointPositions& joints, double fps) {
  static const int kHands[2] = {JointIndex("lhand"), JointIndex("rhand")};
  MotionMeasures m;
  for (int t = 0; t + 1 < joints.frames; ++t) {
    double step_sum = 0.0;
    for (int j = 0; j < motion::kJointCount; ++j) {
      const double speed = (joints.At(t + 1, j) - joints.At(t, j)).norm() * fps;
      step_sum += speed;
      if (j == kHands[0] || j == kHands[1]) m.hand_speeds.push_back(float(speed));
    }
    m.joint_speed_sum += step_sum;
    m.step_speeds.push_back(float(step_sum / motion::kJointCount));
  }
  m.joint_speed_count = (long long)std::max(0, joints.frames - 1) * motion::kJointCount;
  for (int t = 0; t < joints.frames; ++t) {
    const Eigen::Vector3d step = joints.At(t, 0) - joints.At(0, 0);  // joint 0: the pelvis
    m.pelvis_max_distance = std::max(m.pelvis_max_distance, std::hypot(step.x(), step.z()));
  }
  return m;
}

double SourceSpeed(const std::vector<SourceSpan>& spans,
                   const std::vector<MotionMeasures>& database) {
  double weighted = 0.0, weights = 0.0;
  for (const SourceSpan& span : spans) {
    if (span.track < 0 || std::size_t(span.track) >= database.size()) continue;
    const std::vector<float>& steps = database[std::size_t(span.track)].step_speeds;
    const int first = std::max(0, span.first);
    const int last = std::min(span.last, int(steps.size()));  // steps first .. last - 1
    if (last <= first || span.output_frames <= 0) continue;
    double sum = 0.0;
    for (int t = first; t < last; ++t) sum += steps[std::size_t(t)];
    weighted += sum / (last - first) * span.output_frames;
    weights += span.output_frames;
  }
  return weights > 0.0 ? weighted / weights : 0.0;
}

double PercentileOf(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double position = (double(values.size()) - 1.0) * std::clamp(p, 0.0, 100.0) / 100.0;
  const std::size_t below = std::size_t(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (values[above] - values[below]) * (position - double(below));
}

MotionSummary SummarizeMotions(const std::vector<MotionMeasures>& dances) {
  MotionSummary s;
  s.dances = int(dances.size());
  double speed_sum = 0.0;
  long long speed_count = 0;
  std::vector<double> hands, pelvis;
  for (const MotionMeasures& m : dances) {
    speed_sum += m.joint_speed_sum;
    speed_count += m.joint_speed_count;
    hands.insert(hands.end(), m.hand_speeds.begin(), m.hand_speeds.end());
    pelvis.push_back(m.pelvis_max_distance);
  }
  s.mean_joint_speed = speed_count > 0 ? speed_sum / double(speed_count) : 0.0;
  s.hand_p99_speed = PercentileOf(std::move(hands), 99.0);
  s.pelvis_max_distance = pelvis.empty() ? 0.0 : *std::max_element(pelvis.begin(), pelvis.end());
  s.pelvis_median_distance = PercentileOf(std::move(pelvis), 50.0);
  return s;
}

}  // namespace choreo::bench
