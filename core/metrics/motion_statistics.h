// How a set of dances moves, as plain physical statistics for comparing synthetic motion with real
// motion capture (the realism report): per joint group the distribution of joint
// speeds (frame-to-frame FK steps x fps, pooled over every frame of every clip: mean, median,
// 99th percentile), how fast the pelvis travels across the floor, how much the pelvis rises and
// sinks, and how much of the time the feet are planted.
#pragma once

#include <array>
#include <string_view>
#include <vector>

#include "core/motion/motion.h"

namespace choreo::metrics {

enum class JointGroup : int { kPelvis, kHands, kWrists, kFeet, kHead, kAll };
inline constexpr int kJointGroupCount = 6;

// "pelvis", "hands", "wrists", "feet", "head", "all 24 joints".
std::string_view JointGroupName(JointGroup group);
// AIST++ joint indices of the group: pelvis = root (0); hands = 22, 23; wrists = 20, 21;
// feet = 10, 11 (SMPL's L_Foot / R_Foot, the ball of the foot, AIST++'s "ltoes" / "rtoes");
// head = 15; all = 0..23.
const std::vector<int>& JointGroupJoints(JointGroup group);

struct SpeedDistribution {
  double mean = 0.0, p50 = 0.0, p99 = 0.0;  // m/s
};

// A foot is planted in a frame when its lower joint (ankle or ball) is within `height` of the
// floor under it (the lowest foot joint within `floor_window_seconds` either side, so that a
// clip on a raised, sunken or drifting floor needs no calibration) and its ball moves slower
// than `speed` horizontally.
struct FootContactSettings {
  double height = 0.05;               // metres, range (0, 1]
  double speed = 0.3;                 // m/s, range (0, 10]
  double floor_window_seconds = 1.0;  // range (0, 60]
  void Validate() const;              // throws Error(kUsage)
};

struct MotionStatistics {
  int clips = 0;
  double seconds = 0.0;
  std::array<SpeedDistribution, kJointGroupCount> speed;  // JointGroup order
  double floor_travel = 0.0;        // mean horizontal speed of the pelvis, m/s
  double pelvis_height_std = 0.0;   // standard deviation of the pelvis height within a clip, m
                                    // (clips weighted by their frames)
  double foot_contact_share = 0.0;  // of foot-frames (two feet per frame) that are planted
};

// Collects clips one by one; Summary() pools them.
class MotionStatisticsAccumulator {
 public:
  explicit MotionStatisticsAccumulator(const FootContactSettings& contact = {});

  // `joints` at `fps` frames per second: at least two finite frames (throws
  // Error(kInvalidInput) naming the statistics otherwise), fps in (0, 1000].
  void Add(const motion::JointPositions& joints, double fps);
  // Zeros if nothing was added.
  MotionStatistics Summary() const;

 private:
  FootContactSettings contact_;
  std::array<std::vector<float>, kJointGroupCount> speeds_;
  int clips_ = 0;
  long long frames_ = 0, steps_ = 0, foot_frames_ = 0, planted_ = 0;
  double seconds_ = 0.0, travel_sum_ = 0.0, height_variance_sum_ = 0.0;
};

// Per-clip convenience: the statistics of one clip.
MotionStatistics ComputeMotionStatistics(const motion::JointPositions& joints, double fps,
                                         const FootContactSettings& contact = {});

}  // namespace choreo::metrics
