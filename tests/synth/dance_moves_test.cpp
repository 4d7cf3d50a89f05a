// The move vocabulary: every move keys a pose on every one of its beats (so every beat is an
// accent), moves its feet only by swings that land on the floor, and mirrors cleanly.
#include "synth/dance_moves.h"

#include <gtest/gtest.h>

#include <cmath>

namespace choreo::synth {
namespace {

DanceTracks StartTracks(const MoveContext& context) {
  DanceTracks tracks;
  for (Side side : {Side::kLeft, Side::kRight}) {
    FootKey key;
    const Eigen::Vector2d home = context.Home(side);
    key.toe = Eigen::Vector3d(home.x(), 0.0, home.y());
    tracks.feet[static_cast<int>(side)].Add(key);
  }
  return tracks;
}

TEST(SynthDanceMoves, EveryMoveKeysEveryBeat) {
  const DanceStyle& style = DanceStyles()[0];
  const Dancer dancer = MakeDancer(1);
  for (const MoveSpec& move : Moves()) {
    for (bool mirrored : {false, true}) {
      SCOPED_TRACE(std::string(move.name) + (mirrored ? " mirrored" : ""));
      util::Random random(3);
      MoveFrame frame;
      frame.start_beat = 10;
      frame.mirrored = mirrored;
      DanceTracks scratch;
      MoveContext probe(scratch, frame, style, dancer, move.beats, random);
      DanceTracks tracks = StartTracks(probe);
      MoveContext context(tracks, frame, style, dancer, move.beats, random);
      move.build(context);
      for (int channel = 0; channel < kPoseChannels; ++channel) {
        std::vector<double> beats;
        for (const Key& k : tracks.pose[channel].keys()) beats.push_back(k.beat);
        std::vector<double> expected;
        for (int b = 1; b <= move.beats; ++b) expected.push_back(10 + b);
        EXPECT_EQ(beats, expected) << "channel " << channel;
      }
      // Feet: keys inside the move, and the move ends with both feet on the floor.
      for (const FootTrack& foot : tracks.feet) {
        for (const FootKey& k : foot.keys()) {
          EXPECT_GE(k.beat, 0.0);
          EXPECT_LE(k.beat, 10.0 + move.beats);
          EXPECT_GE(k.toe.y(), 0.0);
        }
        EXPECT_EQ(foot.Last().toe.y(), 0.0);
        EXPECT_TRUE(foot.At(10.0 + move.beats).planted);
      }
    }
  }
}

TEST(SynthDanceMoves, MirroringSwapsSides) {
  Pose p;
  p.weight = 0.2, p.heading = 30, p.shift_x = 0.05, p.spine_twist = 10, p.spine_bend = 7;
  p.left.raise = 40, p.right.raise = -70;
  const Pose m = Mirrored(p);
  EXPECT_DOUBLE_EQ(m.weight, 0.8);
  EXPECT_DOUBLE_EQ(m.heading, -30);
  EXPECT_DOUBLE_EQ(m.shift_x, -0.05);
  EXPECT_DOUBLE_EQ(m.spine_twist, -10);
  EXPECT_DOUBLE_EQ(m.spine_bend, 7);
  EXPECT_DOUBLE_EQ(m.left.raise, -70);
  EXPECT_DOUBLE_EQ(m.right.raise, 40);
  const PoseChannels a = ToChannels(Mirrored(m)), b = ToChannels(p);
  for (int i = 0; i < kPoseChannels; ++i) EXPECT_DOUBLE_EQ(a[i], b[i]);
}

TEST(SynthDanceMoves, MirrorImageArmsAreMirrorImages) {
  // The same Arm values on both sides give joint positions mirrored across x = 0.
  Pose p;
  p.left.raise = 30, p.left.forward = 50, p.left.elbow = 70, p.left.twist = 20,
  p.left.wrist_flex = 15;
  p.right = p.left;
  Eigen::Quaterniond r[motion::kJointCount];
  for (auto& q : r) q.setIdentity();
  PoseRotations(p, r);
  // Compare rotations: M R M with M = diag(-1, 1, 1) turns the left arm's into the right arm's.
  const Eigen::Matrix3d mirror = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  for (auto [left, right] : {std::pair{motion::kLeftShoulder, motion::kRightShoulder},
                             std::pair{motion::kLeftElbow, motion::kRightElbow},
                             std::pair{motion::kLeftInnerShoulder, motion::kRightInnerShoulder}}) {
    const Eigen::Matrix3d expected = mirror * r[left].toRotationMatrix() * mirror;
    EXPECT_LT((expected - r[right].toRotationMatrix()).norm(), 1e-12) << left;
  }
}

}  // namespace
}  // namespace choreo::synth
