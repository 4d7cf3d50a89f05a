#include "core/metrics/motion_statistics.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "core/error.h"
#include "core/metrics/joint_input.h"

namespace choreo::metrics {
namespace {

using motion::JointPositions;

// numpy.percentile's default (linear between the two closest ranks); sorts `values` partly.
double Percentile(std::vector<float>& values, double q) {
  if (values.empty()) return 0.0;
  const double rank = q / 100.0 * double(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(rank));
  std::nth_element(values.begin(), values.begin() + lo, values.end());
  const double a = values[lo];
  if (lo + 1 >= values.size()) return a;
  const double b = *std::min_element(values.begin() + lo + 1, values.end());
  return a + (b - a) * (rank - double(lo));
}

double HorizontalDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

// The floor under each frame: the lowest foot joint within `window` frames either side. Motion
// capture fits drift up and down by centimetres over a minute, so one floor per clip would not do.
std::vector<double> LocalFloor(const JointPositions& joints, int window) {
  std::vector<double> lowest(std::size_t(joints.frames));
  for (int f = 0; f < joints.frames; ++f) {
    double y = joints.At(f, motion::kLeftAnkle).y();
    for (int j : {motion::kRightAnkle, motion::kLeftToes, motion::kRightToes})
      y = std::min(y, joints.At(f, j).y());
    lowest[std::size_t(f)] = y;
  }
  std::vector<double> floor(lowest.size());
  for (int f = 0; f < joints.frames; ++f) {
    const int a = std::max(0, f - window), b = std::min(joints.frames - 1, f + window);
    floor[std::size_t(f)] = *std::min_element(lowest.begin() + a, lowest.begin() + b + 1);
  }
  return floor;
}

}  // namespace

std::string_view JointGroupName(JointGroup group) {
  static constexpr std::string_view kNames[kJointGroupCount] = {"pelvis", "hands", "wrists",
                                                                "feet",   "head",  "all 24 joints"};
  return kNames[static_cast<int>(group)];
}

const std::vector<int>& JointGroupJoints(JointGroup group) {
  static const std::array<std::vector<int>, kJointGroupCount> groups = [] {
    std::array<std::vector<int>, kJointGroupCount> g;
    g[0] = {motion::kRoot};
    g[1] = {motion::kLeftHand, motion::kRightHand};
    g[2] = {motion::kLeftWrist, motion::kRightWrist};
    g[3] = {motion::kLeftToes, motion::kRightToes};
    g[4] = {motion::kHead};
    g[5].resize(motion::kJointCount);
    std::iota(g[5].begin(), g[5].end(), 0);
    return g;
  }();
  return groups[static_cast<int>(group)];
}

void FootContactSettings::Validate() const {
  Require(std::isfinite(height) && height > 0 && height <= 1, ErrorKind::kUsage,
          "foot contact: height must be in (0, 1] m, got " + std::to_string(height));
  Require(std::isfinite(speed) && speed > 0 && speed <= 10, ErrorKind::kUsage,
          "foot contact: speed must be in (0, 10] m/s, got " + std::to_string(speed));
  Require(
      std::isfinite(floor_window_seconds) && floor_window_seconds > 0 && floor_window_seconds <= 60,
      ErrorKind::kUsage,
      "foot contact: floor window must be in (0, 60] s, got " +
          std::to_string(floor_window_seconds));
}

MotionStatisticsAccumulator::MotionStatisticsAccumulator(const FootContactSettings& contact)
    : contact_(contact) {
  contact_.Validate();
}

void MotionStatisticsAccumulator::Add(const JointPositions& joints, double fps) {
  Require(std::isfinite(fps) && fps > 0 && fps <= 1000, ErrorKind::kInvalidInput,
          "motion statistics: fps must be in (0, 1000], got " + std::to_string(fps));
  CheckJoints(joints, 2, "joint positions", "motion statistics");
  const int n = joints.frames;
  for (int g = 0; g < kJointGroupCount; ++g) {
    for (int j : JointGroupJoints(static_cast<JointGroup>(g))) {
      for (int f = 1; f < n; ++f) {
        speeds_[g].push_back(
            static_cast<float>((joints.At(f, j) - joints.At(f - 1, j)).norm() * fps));
      }
    }
  }
  double height_sum = 0.0, height_square_sum = 0.0;
  for (int f = 0; f < n; ++f) {
    const double y = joints.At(f, motion::kRoot).y();
    height_sum += y, height_square_sum += y * y;
    if (f > 0) travel_sum_ += HorizontalDistance(joints.At(f, 0), joints.At(f - 1, 0)) * fps;
  }
  const double mean_height = height_sum / n;
  height_variance_sum_ += std::max(0.0, height_square_sum - n * mean_height * mean_height);

  const std::vector<double> floor =
      LocalFloor(joints, std::max(1, int(std::lround(contact_.floor_window_seconds * fps))));
  const int feet[2][2] = {{motion::kLeftAnkle, motion::kLeftToes},
                          {motion::kRightAnkle, motion::kRightToes}};
  for (int f = 1; f < n; ++f) {
    for (const auto& foot : feet) {
      const double low = std::min(joints.At(f, foot[0]).y(), joints.At(f, foot[1]).y());
      const double speed =
          HorizontalDistance(joints.At(f, foot[1]), joints.At(f - 1, foot[1])) * fps;
      planted_ += low - floor[std::size_t(f)] < contact_.height && speed < contact_.speed;
      ++foot_frames_;
    }
  }
  ++clips_;
  frames_ += n;
  steps_ += n - 1;
  seconds_ += n / fps;
}

MotionStatistics MotionStatisticsAccumulator::Summary() const {
  MotionStatistics s;
  s.clips = clips_;
  s.seconds = seconds_;
  if (clips_ == 0) return s;
  for (int g = 0; g < kJointGroupCount; ++g) {
    std::vector<float> v = speeds_[g];
    double sum = 0.0;
    for (float x : v) sum += x;
    s.speed[g].mean = sum / double(v.size());
    s.speed[g].p50 = Percentile(v, 50.0);
    s.speed[g].p99 = Percentile(v, 99.0);
  }
  s.floor_travel = travel_sum_ / double(steps_);
  s.pelvis_height_std = std::sqrt(height_variance_sum_ / double(frames_));
  s.foot_contact_share = double(planted_) / double(foot_frames_);
  return s;
}

MotionStatistics ComputeMotionStatistics(const JointPositions& joints, double fps,
                                         const FootContactSettings& contact) {
  MotionStatisticsAccumulator accumulator(contact);
  accumulator.Add(joints, fps);
  return accumulator.Summary();
}

}  // namespace choreo::metrics
