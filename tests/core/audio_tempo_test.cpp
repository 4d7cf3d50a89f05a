#include "core/audio/tempo.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/audio_reference.h"
#include "tests/support/test_support.h"

namespace choreo::audio {
namespace {

// An envelope of impulses every `period` frames.
std::vector<float> Pulses(int frames, int period, int first = 10) {
  std::vector<float> env(frames, 0.0f);
  for (int t = first; t < frames; t += period) env[t] = 1.0f;
  return env;
}

TEST(AudioTempo, GridWindowAndPriorOnlyForSilence) {
  EXPECT_EQ(TempogramWindow(30720, 512, 8.0), 480);
  EXPECT_EQ(TempogramWindow(15360, 512, 8.0), 240);
  EXPECT_TRUE(std::isinf(LagToBpm(0, 30720, 512)));
  EXPECT_DOUBLE_EQ(LagToBpm(30, 30720, 512), 120.0);
  EXPECT_DOUBLE_EQ(LagToBpm(28, 30720, 512), 3600.0 / 28);
  std::vector<float> zeros(600, 0.0f);
  EXPECT_DOUBLE_EQ(EstimateTempo(zeros.data(), 600, 30720, 512), 120.0);  // prior only
  const std::vector<double> g = MeanTempogram(zeros.data(), 600, 480);
  for (double v : g) EXPECT_EQ(v, 0.0);
}

TEST(AudioTempo, PulseTrainsGiveTheirTempoAndNormalisedLagZero) {
  for (int period : {24, 28, 30, 40}) {
    const std::vector<float> env = Pulses(1800, period);
    const std::vector<double> g = MeanTempogram(env.data(), 1800, 480);
    EXPECT_NEAR(g[0], 1.0, 1e-6);  // every non-empty column is normalised by its lag 0
    EXPECT_DOUBLE_EQ(EstimateTempo(env.data(), 1800, 30720, 512), 3600.0 / period) << period;
  }
  // The prior picks between metrical levels: 20-frame pulses (180 BPM) centred at 90 -> 90.
  const std::vector<float> env = Pulses(1800, 20);
  TempoSettings slow;
  slow.start_bpm = 90;
  EXPECT_DOUBLE_EQ(EstimateTempo(env.data(), 1800, 30720, 512, slow), 90.0);
  TempoSettings bad;
  bad.start_bpm = 0;
  EXPECT_THROW(EstimateTempo(env.data(), 1800, 30720, 512, bad), std::exception);
}

TEST(AudioTempo, MatchesLibrosaExactlyFromItsEnvelope) {
  CHOREO_REQUIRE_SHARED();
  for (const std::string& path : testing::ReferencePaths()) {
    const testing::Reference& ref = testing::LoadReference(path);
    EXPECT_DOUBLE_EQ(EstimateTempo(ref.onset_env.data(), ref.frames, ref.sample_rate, 512),
                     ref.tempo)
        << ref.name;
  }
}

}  // namespace
}  // namespace choreo::audio
