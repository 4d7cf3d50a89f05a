// BeatAlign against Bailando's BA on the reference motions (synthetic 120 BPM music grid).
#include "core/metrics/beat_align.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/metrics/kinematic_beats.h"
#include "tests/core/metrics_refs.h"

namespace choreo::metrics {
namespace {

std::vector<int> ToInts(const std::vector<double>& values) {
  return std::vector<int>(values.begin(), values.end());
}

TEST(BeatAlign, MatchesBailandoOnTheReferenceMotion) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File file = refs::Open();
  const std::string stem = file.AttributeString("/", "beat_align_motion");
  const std::vector<int> music = ToInts(file.AttributeDoubles("/", "beat_align_music_beats"));
  ASSERT_EQ(music.size(), 19u);
  const motion::JointPositions joints = refs::Joints(file, stem);
  const double score = BeatAlignScore(music, DetectKinematicBeats(joints).beats);
  EXPECT_NEAR(score, file.AttributeDouble("/", "beat_align_ref"), 1e-9);
}

TEST(BeatAlign, MatchesTheGridReferenceOfEveryMotion) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File file = refs::Open();
  for (const std::string& stem : refs::Stems(file)) {
    const motion::JointPositions joints = refs::Joints(file, stem);
    // The grid rule of the reference: arange(15, T-1, 30), i.e. a 120 BPM grid cut at T-1.
    std::vector<int> grid;
    for (int b = 15; b < 100000; b += 30) grid.push_back(b);
    const std::vector<int> music = BeatsBefore(grid, joints.frames - 1);
    EXPECT_EQ(music, ToInts(file.AttributeDoubles("/" + stem, "beat_align_grid120bpm_music_beats")))
        << stem;
    EXPECT_NEAR(BeatAlignScore(music, DetectKinematicBeats(joints).beats),
                file.AttributeDouble("/" + stem, "beat_align_grid120bpm"), 1e-9)
        << stem;
  }
}

TEST(BeatAlign, ScoresDistanceToTheNearestBeat) {
  EXPECT_DOUBLE_EQ(BeatAlignScore({10, 40, 70}, {10, 40, 70}), 1.0);
  // One music beat 3 frames (= sigma) from its nearest dance beat: exp(-1/2).
  EXPECT_DOUBLE_EQ(BeatAlignScore({13}, {10, 40}), std::exp(-0.5));
  // Bailando's direction averages over music beats, FACT's over dance beats.
  BeatAlignSettings fact;
  fact.direction = BeatAlignDirection::kDanceToMusic;
  EXPECT_DOUBLE_EQ(BeatAlignScore({10}, {10, 100}), 1.0);
  EXPECT_NEAR(BeatAlignScore({10}, {10, 100}, fact), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(BeatAlignScore({10, 20}, {}), 0.0);
  EXPECT_THROW(BeatAlignScore({}, {1, 2}), Error);
  BeatAlignSettings bad;
  bad.sigma_frames = 0;
  EXPECT_THROW(BeatAlignScore({1}, {1}, bad), Error);
}

TEST(BeatAlign, BeatsBeforeKeepsIndicesInRange) {
  EXPECT_EQ(BeatsBefore({-1, 0, 5, 9, 10, 12}, 10), (std::vector<int>{0, 5, 9}));
}

}  // namespace
}  // namespace choreo::metrics
