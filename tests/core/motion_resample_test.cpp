#include "core/motion/resample.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/motion/quaternion.h"
#include "core/motion/spline.h"
#include "tests/support/random_motion.h"

namespace choreo::motion {
namespace {

void ExpectSameFrame(const Motion& a, int fa, const Motion& b, int fb) {
  EXPECT_EQ(a.root_positions[fa], b.root_positions[fb]);
  for (int j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(a.Rotation(fa, j).coeffs(), b.Rotation(fb, j).coeffs()) << fa << " " << j;
  }
}

TEST(MotionResample, SameLengthIsTheIdentity) {
  const Motion m = testing::RandomMotion(100, 4, 2.5);
  const Motion out = ResampleSegment(m, 17, 40, 40);
  ASSERT_EQ(out.FrameCount(), 40);
  for (int k = 0; k < 40; ++k) ExpectSameFrame(out, k, m, 17 + k);
}

TEST(MotionResample, EndsMapOntoEndsAndDoublingKeepsEverySourceFrame) {
  const Motion m = testing::RandomMotion(60, 5);
  const Motion slow = ResampleSegment(m, 10, 21, 41);  // half speed
  ASSERT_EQ(slow.FrameCount(), 41);
  for (int k = 0; k <= 20; ++k) ExpectSameFrame(slow, 2 * k, m, 10 + k);
  const Motion fast = ResampleSegment(m, 10, 21, 11);  // double speed
  for (int k = 0; k <= 10; ++k) ExpectSameFrame(fast, k, m, 10 + 2 * k);
  // Any stretch keeps both end frames (segments are beat to beat).
  for (int length : {2, 7, 33, 64}) {
    const Motion r = ResampleSegment(m, 10, 21, length);
    ExpectSameFrame(r, 0, m, 10);
    ExpectSameFrame(r, length - 1, m, 30);
    for (const auto& q : r.local_rotations) EXPECT_NEAR(q.norm(), 1.0, 1e-14);
  }
}

TEST(MotionResample, UniformMotionStaysUniform) {
  Motion m;
  m.Resize(30);
  const Eigen::Vector3d v(0.01, 0.0, -0.02), w(0.0, 0.03, 0.01);
  for (int f = 0; f < 30; ++f) {
    m.root_positions[f] = Eigen::Vector3d(0, 1, 0) + f * v;
    for (int j = 0; j < kJointCount; ++j) m.Rotation(f, j) = Exp((f + j) * w);
  }
  const Motion r = ResampleSegment(m, 5, 11, 26);  // 10 intervals -> 25
  for (int k = 0; k < 26; ++k) {
    const double t = 5 + k * 10.0 / 25.0;
    EXPECT_LT((r.root_positions[k] - (Eigen::Vector3d(0, 1, 0) + t * v)).norm(), 1e-12);
    for (int j = 0; j < kJointCount; ++j) {
      EXPECT_LT(r.Rotation(k, j).angularDistance(Exp((t + j) * w)), 1e-9);
    }
  }
}

TEST(MotionResample, SingleFramesAndFrameRates) {
  const Motion m = testing::RandomMotion(61, 6);
  const Motion repeated = ResampleSegment(m, 8, 1, 5);
  for (int k = 0; k < 5; ++k) ExpectSameFrame(repeated, k, m, 8);
  ExpectSameFrame(ResampleSegment(m, 8, 9, 1), 0, m, 8);

  const Motion half = ResampleFrameRate(m, 30.0);
  EXPECT_EQ(half.fps, 30.0);
  ASSERT_EQ(half.FrameCount(), 31);
  for (int k = 0; k < 31; ++k) ExpectSameFrame(half, k, m, 2 * k);
  const Motion same = ResampleFrameRate(m, 60.0);
  ASSERT_EQ(same.FrameCount(), 61);
  for (int k = 0; k < 61; ++k) ExpectSameFrame(same, k, m, k);
  EXPECT_EQ(ResampleFrameRate(m, 120.0).FrameCount(), 121);
}

// Resampling reuses each key's tangents and each interval's Hermite terms across samples: the
// frames must still be the splines' own, bit for bit (generated dances are compared by bytes).
void ExpectTheSplinesAt(const Motion& m, double time, const Motion& out, int frame) {
  const int n = m.FrameCount();
  EXPECT_EQ(out.root_positions[frame], PositionSpline(m.root_positions.data(), n, time)) << time;
  for (int j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(out.Rotation(frame, j).coeffs(),
              RotationSpline(&m.local_rotations[j], n, time, kJointCount).coeffs())
        << time << " " << j;
  }
}

TEST(MotionResample, FramesAreTheSplinesBitForBit) {
  const Motion m = testing::RandomMotion(90, 8, 2.5);
  for (int length : {2, 9, 21, 26, 40, 77, 150}) {  // faster, slower, and many per interval
    const Motion r = ResampleSegment(m, 30, 21, length);
    for (int k = 0; k < length; ++k) {
      ExpectTheSplinesAt(m, 30 + double(std::int64_t(k) * 20) / (length - 1), r, k);
    }
  }
  const Motion rate = ResampleFrameRate(m, 47.0);
  for (int k = 0; k < rate.FrameCount(); ++k) ExpectTheSplinesAt(m, k * 60.0 / 47.0, rate, k);
  Eigen::Vector3d root;
  Eigen::Quaterniond rotations[kJointCount];
  Motion one;
  one.Resize(1);
  SamplePose(m, 12.375, &root, rotations);
  one.root_positions[0] = root;
  std::copy(rotations, rotations + kJointCount, one.local_rotations.begin());
  ExpectTheSplinesAt(m, 12.375, one, 0);
}

TEST(MotionResample, AtGivenTimesWholeTimesAreFramesAndOthersTheSplines) {
  const Motion m = testing::RandomMotion(50, 9, 2.5);
  const std::vector<double> times = {3.0, 3.25, 7.9, 7.0, 49.0, 0.0, 21.5};  // any order
  const Motion r = ResampleAt(m, times);
  ASSERT_EQ(r.FrameCount(), int(times.size()));
  EXPECT_EQ(r.fps, m.fps);
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (times[k] == std::floor(times[k])) {
      ExpectSameFrame(r, int(k), m, int(times[k]));
    } else {
      ExpectTheSplinesAt(m, times[k], r, int(k));
    }
  }
  // A uniform grid gives ResampleSegment's frames exactly.
  std::vector<double> grid;
  for (int k = 0; k < 31; ++k) grid.push_back(10 + double(k * 20) / 30);
  const Motion a = ResampleAt(m, grid), b = ResampleSegment(m, 10, 21, 31);
  for (int k = 0; k < 31; ++k) ExpectSameFrame(a, k, b, k);
}

TEST(MotionResample, RangesOutsideTheMotionAreErrors) {
  const Motion m = testing::RandomMotion(20, 7);
  EXPECT_THROW(ResampleSegment(m, 15, 6, 10), Error);
  EXPECT_THROW(ResampleSegment(m, -1, 6, 10), Error);
  EXPECT_THROW(ResampleSegment(m, 0, 0, 10), Error);
  EXPECT_THROW(ResampleSegment(m, 0, 5, 0), Error);
  EXPECT_THROW(ResampleFrameRate(m, 0.0), Error);
  EXPECT_THROW(ResampleAt(m, {0.0, 19.5}), Error);
  EXPECT_THROW(ResampleAt(m, {-0.01}), Error);
  EXPECT_THROW(ResampleAt(m, {std::nan("")}), Error);
}

}  // namespace
}  // namespace choreo::motion
