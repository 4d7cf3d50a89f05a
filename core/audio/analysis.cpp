#include "core/audio/analysis.h"
#include "core/util/simd.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>
#include <string>

#include "core/audio/beat_track.h"
#include "core/audio/chroma_cens.h"
#include "core/audio/cqt.h"
#include "core/audio/cqt_full_rate.h"
#include "core/audio/mel_filterbank.h"
#include "core/audio/mfcc.h"
#include "core/audio/onset_strength.h"
#include "core/audio/peak_pick.h"
#include "core/audio/power_to_db.h"
#include "core/audio/stft.h"
#include "core/audio/tempo.h"
#include "core/audio/tuning.h"
#include "core/error.h"
#include "core/log.h"

namespace choreo::audio {
namespace {

// CPU time of the calling thread (Analyze is single-threaded), so stage times do not count the
// time other processes hold the core.
class Stopwatch {
 public:
  // Seconds since the last Lap (or construction).
  double Lap() {
    const double now = Now();
    const double seconds = now - last_;
    last_ = now;
    return seconds;
  }

 private:
  static double Now() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }
  double last_ = Now();
};

constexpr int kNfft = 2048;

// True if no sample is NaN or infinite (x - x is 0 only for finite x): one pass with no early
// exit, so it vectorises.
CHOREO_SIMD_CLONES
bool AllFinite(const float* samples, std::size_t count) {
  int bad = 0;
  for (std::size_t i = 0; i < count; ++i) bad |= !(samples[i] - samples[i] == 0.0f);
  return bad == 0;
}

void ValidateInput(const float* samples, std::size_t count, const AnalysisSettings& settings) {
  Require(settings.fps > 0 && std::isfinite(settings.fps), ErrorKind::kInvalidInput,
          "analysis fps must be positive, got " + std::to_string(settings.fps));
  Require(settings.start_bpm > 0 && std::isfinite(settings.start_bpm), ErrorKind::kInvalidInput,
          "start BPM must be positive, got " + std::to_string(settings.start_bpm));
  Require(
      settings.fixed_bpm >= 0 && std::isfinite(settings.fixed_bpm), ErrorKind::kInvalidInput,
      "a fixed BPM must be positive (or 0 to estimate), got " + std::to_string(settings.fixed_bpm));
  Require(count > 0 && samples != nullptr, ErrorKind::kInvalidInput, "audio has no samples");
  if (AllFinite(samples, count)) return;
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(samples[i])) {
      throw Error(ErrorKind::kInvalidInput,
                  "audio sample " + std::to_string(i) + " is " +
                      (std::isnan(samples[i]) ? "NaN" : "infinite") + " (at " +
                      std::to_string(i / AnalysisSampleRate(settings.fps)) + " s)");
    }
  }
}

}  // namespace

const std::vector<std::string>& CqtAlgorithmNames() {
  static const std::vector<std::string> names = {"full-rate", "librosa"};
  return names;
}

const char* CqtAlgorithmName(CqtAlgorithm algorithm) {
  return CqtAlgorithmNames()[static_cast<std::size_t>(algorithm)].c_str();
}

CqtAlgorithm ParseCqtAlgorithm(const std::string& name) {
  const std::vector<std::string>& names = CqtAlgorithmNames();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<CqtAlgorithm>(i);
  }
  throw Error(ErrorKind::kUsage, "unknown CQT algorithm '" + name + "' (full-rate or librosa)");
}

void RequireAnalysisFps(double fps, const std::string& option) {
  Require(fps == 60.0 || fps == 30.0, ErrorKind::kUsage,
          option + " must be 60 or 30, got " + std::to_string(fps));
}

std::vector<float> CqtChroma(const float* samples, std::size_t count, double sample_rate,
                             double tuning, CqtAlgorithm algorithm) {
  const ChromaCensSettings settings;
  const int frames = FrameCount(count, kHopLength);
  std::vector<float> chroma(static_cast<std::size_t>(settings.n_chroma) * frames, 0.0f);
  if (algorithm == CqtAlgorithm::kFullRate) {
    const FullRateCqt cqt(sample_rate, tuning);
    Require(cqt.Frames(count) == frames, ErrorKind::kInternal, "CQT and STFT frame counts differ");
    cqt.Magnitudes(samples, count, [&](int t0, int n, const float* data) {
      AccumulateChroma(data, 0, cqt.bins(), n, settings, chroma.data() + t0, frames);
    });
  } else {
    const ConstantQ cqt(sample_rate, tuning);
    Require(cqt.Frames(count) == frames, ErrorKind::kInternal, "CQT and STFT frame counts differ");
    cqt.Magnitudes(samples, count, [&](int first_row, int rows, int n, const float* data) {
      AccumulateChroma(data, first_row, rows, n, settings, chroma.data());
    });
  }
  return chroma;
}

AnalysisResult Analyze(const float* samples, std::size_t count, const AnalysisSettings& settings,
                       bool keep_melspec, AnalysisTimings* timings) {
  AnalysisTimings ignored;
  AnalysisTimings& time = timings ? *timings : ignored;
  Stopwatch watch;
  ValidateInput(samples, count, settings);
  const double sr = AnalysisSampleRate(settings.fps);
  AnalysisResult result;
  result.sample_rate = sr;
  result.sample_count = count;
  const int frames = FrameCount(count, kHopLength);
  result.frame_count = frames;

  // Spectral features.
  std::vector<float> mel_db;
  TuningEstimator tuning(sr, kNfft);
  mel_db = MelPowerSpectrogram(samples, count, sr, kNfft, kHopLength, MelSettings{},
                               [&](const float* magnitudes, int n) { tuning.Add(magnitudes, n); });
  time.spectrogram = watch.Lap();
  PowerToDb(mel_db.data(), mel_db.size());
  const Mfcc mfcc(kMelBands, MfccSettings{kMfccCount});
  result.mfcc.resize(static_cast<std::size_t>(kMfccCount) * frames);
  mfcc.Apply(mel_db.data(), frames, frames, result.mfcc.data(), frames);
  time.mfcc = watch.Lap();
  result.onset_env = OnsetStrength(mel_db.data(), kMelBands, frames);
  if (keep_melspec) result.melspec_db = std::move(mel_db);
  mel_db = std::vector<float>();

  // Rhythm.
  const float* env = result.onset_env.data();
  result.onset_peaks = OnsetDetect(env, frames, PeakPickSettings::OnsetDefaults(sr, kHopLength));
  time.onset = watch.Lap();
  const std::vector<double> tempogram =
      MeanTempogram(env, frames, TempogramWindow(sr, kHopLength, TempoSettings{}.ac_size));
  TempoSettings tempo_settings;
  tempo_settings.start_bpm = settings.start_bpm;
  result.tempo_bpm = TempoFromTempogram(tempogram, sr, kHopLength, tempo_settings);
  time.tempo = watch.Lap();
  BeatTrackSettings beat_settings;
  beat_settings.tempo.start_bpm = result.tempo_bpm;
  BeatTrackResult beats = BeatTrack(env, frames, sr, kHopLength, beat_settings, &tempogram);
  result.beats = std::move(beats.frames);
  result.beats_tempo_bpm = beats.tempo_bpm;
  beat_settings.tempo.start_bpm = settings.start_bpm;
  beat_settings.fixed_bpm = settings.fixed_bpm;
  BeatTrackResult beats_default = BeatTrack(env, frames, sr, kHopLength, beat_settings, &tempogram);
  result.beats_default = std::move(beats_default.frames);
  result.beats_default_tempo_bpm = beats_default.tempo_bpm;
  time.beats = watch.Lap();
  if (result.beats_default.empty()) {
    log::Warn((settings.source_name.empty() ? std::string("audio") : settings.source_name) +
              ": no onsets (silent?), so no beats");
  }

  // Harmony: tuning, CQT, chroma CENS.
  result.estimated_tuning = tuning.Estimate();
  tuning = TuningEstimator(sr, kNfft);  // frees the pitch candidates before the CQT
  time.tuning = watch.Lap();
  result.chroma_cens = CqtChroma(samples, count, sr, result.estimated_tuning, settings.cqt);
  time.cqt = watch.Lap();
  ChromaToCens(result.chroma_cens.data(), frames);
  time.cens = watch.Lap();
  return result;
}

MusicFeatures ToMusicFeatures(const AnalysisResult& analysis, double fps) {
  MusicFeatures features;
  const int frames = analysis.frame_count;
  features.fps = fps;
  features.duration_seconds = static_cast<double>(analysis.sample_count) / analysis.sample_rate;
  features.frame_count = frames;
  features.frames.assign(static_cast<std::size_t>(frames) * kMusicFeatureDim, 0.0f);
  for (int t = 0; t < frames; ++t) {
    float* row = features.frames.data() + static_cast<std::size_t>(t) * kMusicFeatureDim;
    row[kOnsetColumn] = analysis.onset_env[t];
    for (int q = 0; q < kMfccCount; ++q) {
      row[kMfccFirstColumn + q] = analysis.mfcc[static_cast<std::size_t>(q) * frames + t];
    }
    for (int c = 0; c < kChromaCount; ++c) {
      row[kChromaFirstColumn + c] = analysis.chroma_cens[static_cast<std::size_t>(c) * frames + t];
    }
  }
  for (std::int64_t p : analysis.onset_peaks) {
    features.frames[static_cast<std::size_t>(p) * kMusicFeatureDim + kPeakColumn] = 1.0f;
  }
  features.beat_frames.assign(analysis.beats_default.begin(), analysis.beats_default.end());
  features.tempo_bpm = features.beat_frames.empty() ? 0.0 : analysis.beats_default_tempo_bpm;
  return features;
}

MusicFeatures AnalyzeSamples(const float* samples, std::size_t count,
                             const AnalysisSettings& settings) {
  return ToMusicFeatures(Analyze(samples, count, settings), settings.fps);
}

}  // namespace choreo::audio
