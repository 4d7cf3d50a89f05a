#include "core/audio/tuning.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/audio/mel_filterbank.h"
#include "tests/support/audio_reference.h"
#include "tests/support/test_support.h"

namespace choreo::audio {
namespace {

TEST(AudioTuning, PitchTuningHistogramOfResiduals) {
  // A440 and its octaves sit exactly on the 36-per-octave grid.
  EXPECT_NEAR(PitchTuning({440.0f, 880.0f, 220.0f}, 0.01, 36), 0.0, 1e-9);
  // A quarter of a bin sharp.
  const float sharp = static_cast<float>(440.0 * std::pow(2.0, 0.25 / 36));
  EXPECT_NEAR(PitchTuning({sharp, sharp * 2, 440.0f}, 0.01, 36), 0.25, 0.0100001);
  // Residuals of 0.95 bin count as -0.05.
  const float flat = static_cast<float>(440.0 * std::pow(2.0, 0.955 / 36));
  EXPECT_NEAR(PitchTuning({flat}, 0.01, 36), -0.05, 0.0100001);
  EXPECT_EQ(PitchTuning({}, 0.01, 36), 0.0);
  EXPECT_EQ(PitchTuning({0.0f, -1.0f}, 0.01, 36), 0.0);
}

double EstimateSine(double freq) {
  const double sr = 30720;
  std::vector<float> y(static_cast<std::size_t>(sr * 2));
  for (std::size_t i = 0; i < y.size(); ++i) {
    y[i] = static_cast<float>(0.5 * std::sin(2 * M_PI * freq * i / sr));
  }
  TuningEstimator estimator(sr, 2048);
  MelPowerSpectrogram(y.data(), y.size(), sr, 2048, 512, MelSettings{},
                      [&](const float* m, int n) { estimator.Add(m, n); });
  EXPECT_GT(estimator.candidates(), 100u);
  return estimator.Estimate();
}

TEST(AudioTuning, SinesOnFftBinsGiveTheirDeviationFromTheGrid) {
  // A sine centred on an FFT bin (15 Hz apart at 30720 Hz) has symmetric neighbours, so
  // piptrack's parabolic shift is 0 and the pitch is exact: the tuning is the pitch's deviation
  // from the 36-per-octave grid around A440, floored to the 0.01 histogram bin.
  for (double freq : {435.0, 450.0, 465.0, 1005.0}) {
    double residual = std::fmod(36 * std::log2(freq / 27.5), 1.0);
    if (residual >= 0.5) residual -= 1.0;
    const double expected = std::floor(residual * 100) / 100;
    EXPECT_NEAR(EstimateSine(freq), expected, 1e-6) << freq;
  }
  TuningEstimator silent(30720, 2048);
  EXPECT_EQ(silent.Estimate(), 0.0);
}

TEST(AudioTuning, MatchesLibrosaOnEveryReference) {
  CHOREO_REQUIRE_SHARED();
  int exact = 0;
  int total = 0;
  for (const std::string& path : testing::ReferencePaths()) {
    const testing::Reference& ref = testing::LoadReference(path);
    TuningEstimator estimator(ref.sample_rate, 2048);
    MelPowerSpectrogram(ref.audio.data(), ref.audio.size(), ref.sample_rate, 2048, 512,
                        MelSettings{}, [&](const float* m, int n) { estimator.Add(m, n); });
    const double tuning = estimator.Estimate();
    // REFERENCE.md 4: exact in practice, one histogram bin off if a residual sits on an edge.
    EXPECT_NEAR(tuning, ref.tuning, 0.0100001) << ref.name;
    exact += tuning == ref.tuning;
    ++total;
  }
  EXPECT_GE(exact, total * 9 / 10);
}

}  // namespace
}  // namespace choreo::audio
