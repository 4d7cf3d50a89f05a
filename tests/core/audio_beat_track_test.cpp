#include "core/audio/beat_track.h"

#include <gtest/gtest.h>

#include "core/audio/tempo.h"
#include "tests/support/audio_reference.h"
#include "tests/support/test_support.h"

namespace choreo::audio {
namespace {

TEST(AudioBeatTrack, PulseTrainBeatsLandOnThePulses) {
  std::vector<float> env(1200, 0.0f);
  std::vector<std::int64_t> pulses;
  for (int t = 30; t < 1200; t += 30) {
    env[t] = 1.0f;
    pulses.push_back(t);
  }
  BeatTrackSettings settings;
  const BeatTrackResult result = BeatTrack(env.data(), 1200, 30720, 512, settings);
  EXPECT_DOUBLE_EQ(result.tempo_bpm, 120.0);
  EXPECT_EQ(result.frames, pulses);
  // Given the tempogram, the result is the same.
  const std::vector<double> g = MeanTempogram(env.data(), 1200, 480);
  EXPECT_EQ(BeatTrack(env.data(), 1200, 30720, 512, settings, &g).frames, pulses);
}

TEST(AudioBeatTrack, SilenceHasNoBeatsAndTempoZero) {
  std::vector<float> env(500, 0.0f);
  const BeatTrackResult result = BeatTrack(env.data(), 500, 30720, 512, BeatTrackSettings{});
  EXPECT_EQ(result.tempo_bpm, 0.0);
  EXPECT_TRUE(result.frames.empty());
  EXPECT_TRUE(BeatTrack(env.data(), 0, 30720, 512, BeatTrackSettings{}).frames.empty());
  EXPECT_THROW(TrackBeats(env.data(), 500, 0, 100, true), std::exception);
}

TEST(AudioBeatTrack, MatchesLibrosaExactlyFromItsEnvelope) {
  CHOREO_REQUIRE_SHARED();
  for (const std::string& path : testing::ReferencePaths()) {
    const testing::Reference& ref = testing::LoadReference(path);
    BeatTrackSettings settings;
    settings.tempo.start_bpm = ref.tempo;
    const BeatTrackResult beats =
        BeatTrack(ref.onset_env.data(), ref.frames, ref.sample_rate, 512, settings);
    EXPECT_EQ(beats.frames, ref.beats) << ref.name;
    EXPECT_DOUBLE_EQ(beats.tempo_bpm, ref.beats_tempo) << ref.name;
    const BeatTrackResult defaults =
        BeatTrack(ref.onset_env.data(), ref.frames, ref.sample_rate, 512, BeatTrackSettings{});
    EXPECT_EQ(defaults.frames, ref.beats_default) << ref.name;
    EXPECT_DOUBLE_EQ(defaults.tempo_bpm, ref.beats_default_tempo) << ref.name;
  }
}

}  // namespace
}  // namespace choreo::audio
