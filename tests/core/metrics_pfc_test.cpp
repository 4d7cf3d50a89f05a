// EDGE's PFC on motions built so that the score can be worked out by hand.
#include "core/metrics/pfc.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace choreo::metrics {
namespace {

using motion::JointPositions;

// Root x accelerates by `root_x_accel` per frame^2, root y follows `root_y_second_diff` (one per
// frame from t = 2), the four foot joints slide along x at the given speeds (metres per frame).
JointPositions Clip(int frames, double root_x_accel, const std::vector<double>& root_y_second_diff,
                    const double foot_speed[4]) {
  JointPositions joints;
  joints.frames = frames;
  joints.xyz.assign(std::size_t(frames) * 72, 0.0);
  const int feet[4] = {motion::kLeftAnkle, motion::kLeftToes, motion::kRightAnkle,
                       motion::kRightToes};
  double y_prev = 0.0, y = 0.0;
  for (int t = 0; t < frames; ++t) {
    double* p = joints.Frame(t);
    p[0] = 0.5 * root_x_accel * t * t;
    if (t >= 2) {
      const double next = 2 * y - y_prev + root_y_second_diff[std::size_t(t - 2)];
      y_prev = y;
      y = next;
    }
    p[1] = 1.0 + y;
    for (int f = 0; f < 4; ++f) {
      p[3 * feet[f] + 0] = foot_speed[f] * t;
      p[3 * feet[f] + 1] = 0.1;
      p[3 * feet[f] + 2] = 0.2 * f;
    }
  }
  return joints;
}

PfcSettings NativeRate() {
  PfcSettings s;
  s.evaluation_fps = 0.0;
  return s;
}

TEST(Pfc, IsTheProductOfTheSlowerFootOfEachSideAndTheRootAcceleration) {
  const double speeds[4] = {0.01, 0.02, 0.04, 0.03};  // min left 0.01, min right 0.03
  const JointPositions clip = Clip(40, 0.002, std::vector<double>(38, 0.0), speeds);
  // a(t)/max = 1 throughout: PFC = 1e4 * 0.01 * 0.03.
  EXPECT_NEAR(PhysicalFootContact(clip, 30.0, NativeRate()), 3.0, 1e-9);
}

TEST(Pfc, ClampsDownwardRootAcceleration) {
  const double speeds[4] = {0.01, 0.02, 0.04, 0.03};
  std::vector<double> y(38);
  for (std::size_t t = 0; t < y.size(); ++t) y[t] = t % 2 == 0 ? -0.003 : 0.003;
  // No horizontal root acceleration: a(t) = 0 on the downward half, 1 on the upward half.
  const JointPositions clip = Clip(40, 0.0, y, speeds);
  EXPECT_NEAR(PhysicalFootContact(clip, 30.0, NativeRate()), 1.5, 1e-9);
}

TEST(Pfc, PlantedFeetOrAStillRootScoreZero) {
  const double planted[4] = {0.0, 0.02, 0.04, 0.03};
  EXPECT_EQ(PhysicalFootContact(Clip(40, 0.002, std::vector<double>(38, 0.0), planted), 30.0,
                                NativeRate()),
            0.0);
  const double sliding[4] = {0.01, 0.02, 0.04, 0.03};
  EXPECT_EQ(
      PhysicalFootContact(Clip(40, 0.0, std::vector<double>(38, 0.0), sliding), 30.0, NativeRate()),
      0.0);
}

TEST(Pfc, SixtyFpsMotionIsScoredOnEveryOtherFrameLikeEdge) {
  const double speeds[4] = {0.005, 0.01, 0.02, 0.015};
  std::vector<double> y(78);
  for (std::size_t t = 0; t < y.size(); ++t) y[t] = 0.001 * std::sin(0.3 * double(t));
  const JointPositions sixty = Clip(80, 0.001, y, speeds);
  JointPositions thirty;
  thirty.frames = 40;
  for (int t = 0; t < 80; t += 2) {
    thirty.xyz.insert(thirty.xyz.end(), sixty.Frame(t), sixty.Frame(t) + 72);
  }
  const double at_sixty = PhysicalFootContact(sixty, 60.0);
  EXPECT_GT(at_sixty, 0.0);
  EXPECT_DOUBLE_EQ(at_sixty, PhysicalFootContact(thirty, 30.0));
  EXPECT_THROW(PhysicalFootContact(sixty, 50.0), Error);  // not a multiple of 30
  JointPositions tiny = sixty;
  tiny.frames = 4;
  tiny.xyz.resize(4 * 72);
  EXPECT_THROW(PhysicalFootContact(tiny, 60.0), Error);  // 2 frames at 30 fps
}

}  // namespace
}  // namespace choreo::metrics
