#include "core/audio/analysis.h"

#include <gtest/gtest.h>

#include <tbb/parallel_for.h>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/util/random.h"
#include "tests/support/audio_reference.h"
#include "tests/support/test_support.h"

namespace choreo::audio {
namespace {

// Clicks (10 ms of 1 kHz) every `period` seconds from 0.5 s, at the analysis rate.
std::vector<float> ClickTrack(double sr, double seconds, double period) {
  std::vector<float> y(static_cast<std::size_t>(sr * seconds), 0.0f);
  for (double t = 0.5; t < seconds; t += period) {
    const auto start = static_cast<std::size_t>(t * sr);
    for (std::size_t i = 0; i < static_cast<std::size_t>(0.01 * sr) && start + i < y.size(); ++i) {
      y[start + i] = static_cast<float>(0.5 * std::sin(2 * M_PI * 1000.0 * i / sr));
    }
  }
  return y;
}

TEST(AudioAnalysis, MatchesLibrosaOnEveryReferenceWithinIssueTolerances) {
  CHOREO_REQUIRE_SHARED();
  const auto paths = testing::ReferencePaths();
  ASSERT_GE(paths.size(), 20u);
  int same_tempo = 0;
  int identical_beats = 0;
  for (const std::string& path : paths) {
    const testing::Reference& ref = testing::LoadReference(path);
    AnalysisSettings settings;
    settings.fps = ref.fps;
    const AnalysisResult a = Analyze(ref.audio.data(), ref.audio.size(), settings, true);
    ASSERT_EQ(a.frame_count, ref.frames) << ref.name;
    EXPECT_LE(testing::MaxAbsDiffAbove(ref.melspec_db, a.melspec_db, 60.0), 0.01) << ref.name;
    EXPECT_LE(testing::MaxAbsDiff(ref.mfcc, a.mfcc), 0.01) << ref.name;
    const float top = *std::max_element(ref.onset_env.begin(), ref.onset_env.end());
    EXPECT_LE(testing::MaxAbsDiff(ref.onset_env, a.onset_env), 1e-3 * top) << ref.name;
    EXPECT_GE(testing::F1(a.onset_peaks, ref.onset_peaks, 0), 0.99) << ref.name;
    // Tempo: within one tempogram bin everywhere, the same on >= 95%.
    const double lag_ref = 60.0 * ref.fps / ref.tempo;
    const double lag = 60.0 * ref.fps / a.tempo_bpm;
    EXPECT_LE(std::abs(lag - lag_ref), 1.0 + 1e-9) << ref.name;
    same_tempo += a.tempo_bpm == ref.tempo;
    EXPECT_GE(testing::F1(a.beats, ref.beats, 1), 0.98) << ref.name;
    EXPECT_GE(testing::F1(a.beats_default, ref.beats_default, 1), 0.98) << ref.name;
    identical_beats += a.beats == ref.beats && a.beats_default == ref.beats_default;
    const testing::CosineStats cos =
        testing::ColumnCosine(ref.chroma_cens, a.chroma_cens, 12, ref.frames);
    EXPECT_GE(cos.mean, 0.99) << ref.name;
    EXPECT_GE(cos.min, 0.97) << ref.name;
  }
  const int n = static_cast<int>(paths.size());
  EXPECT_GE(same_tempo * 100, 95 * n);
  EXPECT_GT(identical_beats * 2, n);  // "identical on most"
}

TEST(AudioAnalysis, MusicFeaturesHoldThe34ColumnsAndDefaultBeats) {
  const double sr = AnalysisSampleRate(60);
  const std::vector<float> y = ClickTrack(sr, 12.0, 0.5);
  AnalysisSettings settings;
  const AnalysisResult a = Analyze(y.data(), y.size(), settings);
  const MusicFeatures f = ToMusicFeatures(a, 60);
  ASSERT_EQ(f.frame_count, 1 + static_cast<int>(y.size() / 512));
  ASSERT_EQ(f.frames.size(), static_cast<std::size_t>(f.frame_count) * kMusicFeatureDim);
  EXPECT_DOUBLE_EQ(f.duration_seconds, 12.0);
  EXPECT_DOUBLE_EQ(f.tempo_bpm, 120.0);
  EXPECT_EQ(f.beat_frames.size(), a.beats_default.size());
  for (int t = 0; t < f.frame_count; t += 97) {
    EXPECT_EQ(f.Frame(t)[kOnsetColumn], a.onset_env[t]);
    EXPECT_EQ(f.Frame(t)[kMfccFirstColumn + 3], a.mfcc[3 * f.frame_count + t]);
    EXPECT_EQ(f.Frame(t)[kChromaFirstColumn + 11], a.chroma_cens[11 * f.frame_count + t]);
  }
  int peaks = 0;
  for (int t = 0; t < f.frame_count; ++t) peaks += f.Frame(t)[kPeakColumn] == 1.0f;
  EXPECT_EQ(peaks, static_cast<int>(a.onset_peaks.size()));
  // The clicks every 0.5 s are beats (30 frames apart), each within a frame of a click.
  ASSERT_GE(f.beat_frames.size(), 20u);
  for (int b : f.beat_frames) {
    const double click = std::round((b / 60.0 - 0.5) / 0.5) * 0.5 + 0.5;
    EXPECT_LE(std::abs(b - click * 60), 1.0) << b;
  }
  // Same input, same output (deterministic).
  const MusicFeatures again = AnalyzeSamples(y.data(), y.size(), settings);
  EXPECT_EQ(again.frames, f.frames);
  EXPECT_EQ(again.beat_frames, f.beat_frames);
}

TEST(AudioAnalysis, ConcurrentAnalysesGiveTheSerialResult) {
  // Several tracks at once (as the indexer runs them): shared FFT plans and CQT bases.
  const double sr = AnalysisSampleRate(60);
  std::vector<std::vector<float>> tracks;
  for (double period : {0.5, 0.45, 0.4, 0.6}) tracks.push_back(ClickTrack(sr, 6.0, period));
  std::vector<MusicFeatures> serial;
  for (const auto& y : tracks)
    serial.push_back(AnalyzeSamples(y.data(), y.size(), AnalysisSettings{}));
  std::vector<MusicFeatures> parallel(tracks.size());
  tbb::parallel_for(std::size_t{0}, tracks.size(), [&](std::size_t i) {
    parallel[i] = AnalyzeSamples(tracks[i].data(), tracks[i].size(), AnalysisSettings{});
  });
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    EXPECT_EQ(parallel[i].frames, serial[i].frames) << i;
    EXPECT_EQ(parallel[i].beat_frames, serial[i].beat_frames) << i;
  }
}

TEST(AudioAnalysis, StartBpmMovesTheTempoPrior) {
  const double sr = AnalysisSampleRate(60);
  const std::vector<float> y = ClickTrack(sr, 12.0, 1.0 / 3);  // 180 BPM clicks
  AnalysisSettings settings;
  settings.start_bpm = 180;
  const MusicFeatures fast = AnalyzeSamples(y.data(), y.size(), settings);
  EXPECT_DOUBLE_EQ(fast.tempo_bpm, 180.0);
  settings.start_bpm = 90;
  const MusicFeatures slow = AnalyzeSamples(y.data(), y.size(), settings);
  EXPECT_DOUBLE_EQ(slow.tempo_bpm, 90.0);
  EXPECT_LT(slow.beat_frames.size(), fast.beat_frames.size());
}

TEST(AudioAnalysis, ThirtyFpsRunsAt15360Hz) {
  const double sr = AnalysisSampleRate(30);
  EXPECT_EQ(sr, 15360.0);
  const std::vector<float> y = ClickTrack(sr, 10.0, 0.5);
  AnalysisSettings settings;
  settings.fps = 30;
  const MusicFeatures f = AnalyzeSamples(y.data(), y.size(), settings);
  EXPECT_EQ(f.frame_count, 1 + static_cast<int>(y.size() / 512));
  EXPECT_DOUBLE_EQ(f.tempo_bpm, 120.0);
  EXPECT_GE(f.beat_frames.size(), 15u);
}

TEST(AudioAnalysis, LibrosaCqtOptionReproducesLibrosasChromaCells) {
  CHOREO_REQUIRE_SHARED();
  EXPECT_EQ(ParseCqtAlgorithm("full-rate"), CqtAlgorithm::kFullRate);
  EXPECT_EQ(ParseCqtAlgorithm("librosa"), CqtAlgorithm::kLibrosaOctaves);
  EXPECT_STREQ(CqtAlgorithmName(CqtAlgorithm::kLibrosaOctaves), "librosa");
  EXPECT_THROW(ParseCqtAlgorithm("octaves"), Error);
  for (const std::string& path : testing::ReferencePaths()) {
    const testing::Reference& ref = testing::LoadReference(path);
    if (ref.fps != 60) continue;
    AnalysisSettings settings;
    settings.cqt = CqtAlgorithm::kLibrosaOctaves;
    const AnalysisResult a = Analyze(ref.audio.data(), ref.audio.size(), settings);
    // REFERENCE.md 4's cell test, which only librosa's own algorithm passes.
    EXPECT_LE(testing::MaxAbsDiff(ref.chroma_cens, a.chroma_cens), 0.03) << ref.name;
    std::size_t close = 0;
    for (std::size_t i = 0; i < a.chroma_cens.size(); ++i)
      close += std::abs(a.chroma_cens[i] - ref.chroma_cens[i]) <= 1e-3;
    EXPECT_GE(close, a.chroma_cens.size() * 99 / 100) << ref.name;
  }
}

TEST(AudioAnalysis, SilenceGivesNoBeatsShortInputIsDefined) {
  const double sr = AnalysisSampleRate(60);
  std::vector<float> silence(static_cast<std::size_t>(sr * 3), 0.0f);
  const AnalysisResult a = Analyze(silence.data(), silence.size(), AnalysisSettings{});
  EXPECT_TRUE(a.beats.empty());
  EXPECT_TRUE(a.beats_default.empty());
  EXPECT_TRUE(a.onset_peaks.empty());
  EXPECT_EQ(a.beats_default_tempo_bpm, 0.0);
  EXPECT_DOUBLE_EQ(a.tempo_bpm, 120.0);  // librosa's feature.tempo on silence: the prior
  EXPECT_EQ(a.estimated_tuning, 0.0);
  for (float v : a.chroma_cens) EXPECT_EQ(v, 0.0f);
  for (int t = 0; t < a.frame_count; ++t) EXPECT_NEAR(a.mfcc[t], -1131.371f, 1e-2);
  const MusicFeatures f = ToMusicFeatures(a, 60);
  EXPECT_TRUE(f.beat_frames.empty());
  EXPECT_EQ(f.tempo_bpm, 0.0);

  // Shorter than one analysis frame (2048 samples): one frame, all defined, no beats.
  util::Random rng(3);
  std::vector<float> tiny(700);
  for (float& v : tiny) v = static_cast<float>((rng.Bits() % 2001) / 1000.0 - 1.0);
  const MusicFeatures t = AnalyzeSamples(tiny.data(), tiny.size(), AnalysisSettings{});
  EXPECT_EQ(t.frame_count, 2);
  EXPECT_TRUE(t.beat_frames.empty());
  for (float v : t.frames) EXPECT_TRUE(std::isfinite(v));
  const MusicFeatures one = AnalyzeSamples(tiny.data(), 1, AnalysisSettings{});
  EXPECT_EQ(one.frame_count, 1);
}

TEST(AudioAnalysis, RejectsEmptyNonFiniteAndBadSettings) {
  std::vector<float> y(5000, 0.1f);
  auto kind_of = [](auto&& fn) {
    try {
      fn();
    } catch (const Error& e) {
      return e.kind();
    }
    return ErrorKind::kInternal;
  };
  EXPECT_EQ(kind_of([&] { AnalyzeSamples(y.data(), 0, AnalysisSettings{}); }),
            ErrorKind::kInvalidInput);
  y[1234] = std::numeric_limits<float>::quiet_NaN();
  try {
    AnalyzeSamples(y.data(), y.size(), AnalysisSettings{});
    FAIL() << "NaN accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput);
    EXPECT_NE(std::string(e.what()).find("1234"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos) << e.what();
  }
  y[1234] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(kind_of([&] { AnalyzeSamples(y.data(), y.size(), AnalysisSettings{}); }),
            ErrorKind::kInvalidInput);
  y[1234] = 0;
  AnalysisSettings bad;
  bad.start_bpm = -5;
  EXPECT_EQ(kind_of([&] { AnalyzeSamples(y.data(), y.size(), bad); }), ErrorKind::kInvalidInput);
  bad.start_bpm = 120;
  bad.fps = 0;
  EXPECT_EQ(kind_of([&] { AnalyzeSamples(y.data(), y.size(), bad); }), ErrorKind::kInvalidInput);
}

}  // namespace
}  // namespace choreo::audio
