// bench/quality/motion_measures: joint and hand speeds and the pelvis's distance from its start,
// on motions whose answers are known by construction.
#include "bench/quality/motion_measures.h"

#include <gtest/gtest.h>

#include <cmath>

namespace choreo::bench {
namespace {

// Every joint at the same place; the whole body moves `step` (x, z) metres per frame.
motion::JointPositions Sliding(int frames, double step_x, double step_z) {
  motion::JointPositions p;
  p.frames = frames;
  p.xyz.assign(std::size_t(frames) * motion::kJointCount * 3, 0.0);
  for (int t = 0; t < frames; ++t) {
    for (int j = 0; j < motion::kJointCount; ++j) {
      p.Frame(t)[j * 3 + 0] = step_x * t;
      p.Frame(t)[j * 3 + 1] = 1.0;
      p.Frame(t)[j * 3 + 2] = step_z * t;
    }
  }
  return p;
}

TEST(MotionMeasures, SpeedsInMetresPerSecondAndThePelvisFarthestOnTheFloor) {
  const MotionMeasures m = MeasureMotion(Sliding(11, 0.03, 0.04), 60.0);  // 0.05 m per frame
  EXPECT_EQ(m.joint_speed_count, 10LL * motion::kJointCount);
  EXPECT_NEAR(m.joint_speed_sum / double(m.joint_speed_count), 3.0, 1e-9);  // 0.05 * 60
  ASSERT_EQ(m.hand_speeds.size(), 20u);                                     // two hands, ten steps
  EXPECT_NEAR(m.hand_speeds[0], 3.0, 1e-5);
  EXPECT_NEAR(m.pelvis_max_distance, 0.5, 1e-12);
}

TEST(MotionMeasures, TheVerticalDoesNotCountAsStraying) {
  motion::JointPositions p = Sliding(5, 0.0, 0.0);
  for (int t = 0; t < 5; ++t) p.Frame(t)[1] = 1.0 + 0.2 * t;  // the pelvis jumps up
  const MotionMeasures m = MeasureMotion(p, 60.0);
  EXPECT_EQ(m.pelvis_max_distance, 0.0);
  EXPECT_GT(m.joint_speed_sum, 0.0);
  EXPECT_EQ(MeasureMotion(Sliding(1, 1.0, 1.0), 60.0).joint_speed_count, 0);
}

TEST(MotionMeasures, ASetPoolsFramesAndTakesTheFarthestDance) {
  const MotionSummary s = SummarizeMotions({MeasureMotion(Sliding(11, 0.01, 0.0), 60.0),
                                            MeasureMotion(Sliding(31, 0.02, 0.0), 60.0),
                                            MeasureMotion(Sliding(3, 0.0, 0.05), 60.0)});
  EXPECT_EQ(s.dances, 3);
  // (10 * 0.6 + 30 * 1.2 + 2 * 3.0) / 42 per joint
  EXPECT_NEAR(s.mean_joint_speed, (10 * 0.6 + 30 * 1.2 + 2 * 3.0) / 42.0, 1e-9);
  EXPECT_NEAR(s.pelvis_max_distance, 0.6, 1e-12);
  EXPECT_NEAR(s.pelvis_median_distance, 0.1, 1e-12);  // 0.1, 0.1, 0.6
  EXPECT_NEAR(s.hand_p99_speed, 3.0, 1e-5);           // the top 4 of 84 are 3.0
  EXPECT_EQ(SummarizeMotions({}).dances, 0);
}

TEST(MotionMeasures, SourceSpeedWeightsEachSpanByItsOutputFrames) {
  // Track 0 moves 0.6 m/s on every step, track 1 1.2 m/s on steps 0-9 and 3.0 m/s after.
  motion::JointPositions fast = Sliding(21, 0.02, 0.0);
  for (int t = 11; t < 21; ++t) {
    for (int j = 0; j < motion::kJointCount; ++j) fast.Frame(t)[j * 3] = 0.2 + 0.05 * (t - 10);
  }
  const std::vector<MotionMeasures> db = {MeasureMotion(Sliding(11, 0.01, 0.0), 60.0),
                                          MeasureMotion(fast, 60.0)};
  ASSERT_EQ(db[1].step_speeds.size(), 20u);
  EXPECT_NEAR(db[1].step_speeds[15], 3.0, 1e-5);
  EXPECT_NEAR(SourceSpeed({{0, 2, 6, 30}}, db), 0.6, 1e-6);
  // Steps 5-14 of track 1: half at 1.2, half at 3.0 -> 2.1, weighted 3 to track 0's 1.
  EXPECT_NEAR(SourceSpeed({{0, 0, 10, 10}, {1, 5, 15, 30}}, db), (0.6 * 10 + 2.1 * 30) / 40, 1e-6);
  // Spans past the end are cut to the track; empty spans and unknown tracks are left out.
  EXPECT_NEAR(SourceSpeed({{1, 10, 99, 5}, {0, 4, 4, 50}, {7, 0, 5, 50}}, db), 3.0, 1e-5);
  EXPECT_EQ(SourceSpeed({}, db), 0.0);
}

TEST(MotionMeasures, PercentileInterpolatesLikeNumpy) {
  EXPECT_DOUBLE_EQ(PercentileOf({4, 1, 3, 2}, 50.0), 2.5);
  EXPECT_DOUBLE_EQ(PercentileOf({4, 1, 3, 2}, 100.0), 4.0);
  EXPECT_DOUBLE_EQ(PercentileOf({4, 1, 3, 2}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(PercentileOf({0, 10}, 99.0), 9.9);
  EXPECT_EQ(PercentileOf({}, 50.0), 0.0);
}

}  // namespace
}  // namespace choreo::bench
