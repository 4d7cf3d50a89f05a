// Keyframed channels: the ease curve stops on every key, tracks interpolate between keys and
// hold outside them, and a foot swing leaves and meets the floor vertically.
#include "synth/keyframes.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace choreo::synth {
namespace {

TEST(SynthKeyframes, EaseStopsOnTheKeysAndIsSymmetric) {
  for (double sharpness : {1.0, 1.7, 2.5}) {
    EXPECT_DOUBLE_EQ(Ease(0.0, sharpness), 0.0);
    EXPECT_DOUBLE_EQ(Ease(1.0, sharpness), 1.0);
    EXPECT_NEAR(Ease(0.5, sharpness), 0.5, 1e-12);
    double previous = 0.0;
    for (int i = 1; i <= 100; ++i) {
      const double u = i / 100.0;
      EXPECT_GE(Ease(u, sharpness), previous);
      previous = Ease(u, sharpness);
      EXPECT_NEAR(Ease(u, sharpness), 1.0 - Ease(1.0 - u, sharpness), 1e-12);
    }
    // Zero slope at both ends: a stop.
    EXPECT_LT(Ease(1e-4, sharpness) / 1e-4, 1e-3);
    EXPECT_LT((1.0 - Ease(1.0 - 1e-4, sharpness)) / 1e-4, 1e-3);
  }
  // Sharper keys hold longer around the key and move faster in the middle.
  EXPECT_LT(Ease(0.2, 2.5), Ease(0.2, 1.0));
  EXPECT_GT(Ease(0.55, 2.5) - Ease(0.45, 2.5), Ease(0.55, 1.0) - Ease(0.45, 1.0));
}

TEST(SynthKeyframes, TrackInterpolatesAndHolds) {
  Track track;
  EXPECT_TRUE(track.empty());
  track.Add(1.0, 10.0);
  track.Add(3.0, 30.0);
  track.Add(2.0, 0.0);  // out of order: inserted in place
  EXPECT_DOUBLE_EQ(track.At(0.0), 10.0);
  EXPECT_DOUBLE_EQ(track.At(1.0), 10.0);
  EXPECT_DOUBLE_EQ(track.At(1.5), 5.0);
  EXPECT_DOUBLE_EQ(track.At(2.0), 0.0);
  EXPECT_DOUBLE_EQ(track.At(2.5), 15.0);
  EXPECT_DOUBLE_EQ(track.At(9.0), 30.0);
  track.Add(2.0, 20.0);  // replaces the key at beat 2
  EXPECT_EQ(track.keys().size(), 3u);
  EXPECT_DOUBLE_EQ(track.At(2.0), 20.0);
}

TEST(SynthKeyframes, FootSwingLeavesAndMeetsTheFloorVertically) {
  FootTrack foot;
  FootKey a;
  a.beat = 0.0;
  a.toe = Eigen::Vector3d(0.0, 0.0, 0.0);
  foot.Add(a);
  FootKey b = a;
  b.beat = 1.0;
  foot.Add(b);  // planted from 0 to 1
  FootKey c = a;
  c.beat = 2.0;
  c.toe = Eigen::Vector3d(0.3, 0.0, 0.1);
  c.lift = 0.08;
  foot.Add(c);  // swing from 1 to 2
  EXPECT_TRUE(foot.At(0.5).planted);
  EXPECT_EQ(foot.At(0.5).toe, a.toe);
  EXPECT_FALSE(foot.At(1.5).planted);
  EXPECT_NEAR(foot.At(1.5).toe.y(), 0.08, 1e-12);
  EXPECT_NEAR(foot.At(1.5).toe.x(), 0.15, 1e-12);
  EXPECT_TRUE(foot.At(2.5).planted);
  EXPECT_EQ(foot.At(2.5).toe, c.toe);
  // While the toe is below 1 cm it does not move sideways.
  for (int i = 0; i <= 1000; ++i) {
    const FootState s = foot.At(1.0 + i / 1000.0);
    if (s.toe.y() >= 0.01) continue;
    const double sideways =
        std::min(std::hypot(s.toe.x(), s.toe.z()), std::hypot(s.toe.x() - 0.3, s.toe.z() - 0.1));
    EXPECT_LT(sideways, 1e-9) << "at beat " << 1.0 + i / 1000.0;
  }
}

TEST(SynthKeyframes, PlantedFootPivotsInPlaceOnItsRaisedHeel) {
  FootTrack foot;
  FootKey a;
  a.toe = Eigen::Vector3d(0.1, 0.0, 0.2);
  foot.Add(a);
  FootKey b = a;
  b.beat = 1.0;
  b.yaw = 1.0;
  b.pitch = 0.3;
  foot.Add(b);
  const FootState s = foot.At(0.5);
  EXPECT_TRUE(s.planted);
  EXPECT_EQ(s.toe, a.toe);
  EXPECT_NEAR(s.yaw, 0.5, 1e-12);
  // Halfway the heel is up by the pivot's raise on top of the keys' pitch.
  EXPECT_NEAR(s.pitch, 0.15 + kPivotHeelRaise, 1e-12);
  // The foot turns only once the heel is off the floor, and is flat again before it stops.
  EXPECT_DOUBLE_EQ(foot.At(0.2).yaw, 0.0);
  EXPECT_DOUBLE_EQ(foot.At(0.8).yaw, 1.0);
  EXPECT_DOUBLE_EQ(foot.At(1.0).pitch, 0.3);
}

TEST(SynthKeyframes, HeelSwivelKeepsTheHeelAndLiftsTheToes) {
  const Eigen::Vector3d heel_to_ball(0.05, 0.0, 0.16);
  FootTrack foot;
  foot.SetHeelToBall(heel_to_ball);
  FootKey a;
  a.toe = Eigen::Vector3d(0.1, 0.0, 0.2);
  a.yaw = 0.2;
  foot.Add(a);
  FootKey later = a;  // the foot would stand here till beat 2: it stays on the swivel's spot
  later.beat = 2.0;
  foot.Add(later);
  foot.InsertTurn(0.0, 1.0, 0.9, FootContact::kHeel);
  const auto rotation = [](double yaw, double pitch) {
    return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX());
  };
  const Eigen::Vector3d heel = a.toe - rotation(a.yaw, 0.0) * heel_to_ball;
  for (int i = 0; i < 100; ++i) {
    const FootState s = foot.At(i / 100.0);
    SCOPED_TRACE(i);
    EXPECT_TRUE(s.planted);
    EXPECT_EQ(s.contact, FootContact::kHeel);
    EXPECT_LE(s.pitch, 0.0) << "the toes rise, the heel stays down";
    EXPECT_NEAR((s.toe - rotation(s.yaw, s.pitch) * heel_to_ball - heel).norm(), 0.0, 1e-12);
    // The toes are off the floor by 1 cm before the foot turns.
    if (s.toe.y() < 0.01) {
      EXPECT_TRUE(std::abs(s.yaw - 0.2) < 1e-12 || std::abs(s.yaw - 0.9) < 1e-12) << s.yaw;
    }
  }
  EXPECT_NEAR(foot.At(0.5).pitch, -kSwivelToeLift, 1e-12);
  const FootState end = foot.At(1.5);
  EXPECT_TRUE(end.planted);
  EXPECT_NEAR(end.yaw, 0.9, 1e-12);
  EXPECT_NEAR((end.toe - (heel + rotation(0.9, 0.0) * heel_to_ball)).norm(), 0.0, 1e-12);
  EXPECT_EQ(foot.At(2.0).toe, end.toe) << "a later hold keeps the swivelled foot where it is";
  EXPECT_DOUBLE_EQ(end.Height(), 0.0);
}

}  // namespace
}  // namespace choreo::synth
