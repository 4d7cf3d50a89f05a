#include "core/audio/analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/audio/beat_track.h"
#include "core/audio/chroma_cens.h"
#include "core/audio/cqt.h"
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

constexpr int kNfft = 2048;
constexpr int kBlockFrames = 64;

void ValidateInput(const float* samples, std::size_t count, const AnalysisSettings& settings) {
  Require(settings.fps > 0 && std::isfinite(settings.fps), ErrorKind::kInvalidInput,
          "analysis fps must be positive, got " + std::to_string(settings.fps));
  Require(settings.start_bpm > 0 && std::isfinite(settings.start_bpm), ErrorKind::kInvalidInput,
          "start BPM must be positive, got " + std::to_string(settings.start_bpm));
  Require(count > 0 && samples != nullptr, ErrorKind::kInvalidInput, "audio has no samples");
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(samples[i])) {
      throw Error(ErrorKind::kInvalidInput,
                  "audio sample " + std::to_string(i) + " is " +
                      (std::isnan(samples[i]) ? "NaN" : "infinite") + " (at " +
                      std::to_string(i / AnalysisSampleRate(settings.fps)) + " s)");
    }
  }
}

// Mel power spectrogram (128, T) and the tuning estimate's pitch candidates, in one STFT pass.
void SpectralPass(const float* samples, std::size_t count, double sr, int frames,
                  std::vector<float>& mel_power, TuningEstimator& tuning) {
  const Stft stft(StftSettings{kNfft, kHopLength, true});
  const MelFilterbank mel(sr, kNfft);
  const int bins = stft.bins();
  std::vector<float> magnitudes(static_cast<std::size_t>(bins) * kBlockFrames);
  std::vector<float> power(static_cast<std::size_t>(bins) * kBlockFrames);
  std::vector<float> block_mel(static_cast<std::size_t>(kMelBands) * kBlockFrames);
  mel_power.assign(static_cast<std::size_t>(kMelBands) * frames, 0.0f);
  for (int t0 = 0; t0 < frames; t0 += kBlockFrames) {
    const int n = std::min(kBlockFrames, frames - t0);
    stft.Magnitudes(samples, count, t0, n, magnitudes.data());
    tuning.Add(magnitudes.data(), n);
    // Power, transposed to bin-major for the mel product (padding frames are zero).
    std::fill(power.begin(), power.end(), 0.0f);
    for (int f = 0; f < n; ++f) {
      const float* m = magnitudes.data() + static_cast<std::size_t>(f) * bins;
      for (int k = 0; k < bins; ++k)
        power[static_cast<std::size_t>(k) * kBlockFrames + f] = m[k] * m[k];
    }
    mel.Apply(power.data(), kBlockFrames, block_mel.data());
    for (int i = 0; i < kMelBands; ++i) {
      std::copy(block_mel.begin() + static_cast<std::ptrdiff_t>(i) * kBlockFrames,
                block_mel.begin() + static_cast<std::ptrdiff_t>(i) * kBlockFrames + n,
                mel_power.begin() + static_cast<std::ptrdiff_t>(i) * frames + t0);
    }
  }
}

}  // namespace

AnalysisResult Analyze(const float* samples, std::size_t count, const AnalysisSettings& settings,
                       bool keep_melspec) {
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
  SpectralPass(samples, count, sr, frames, mel_db, tuning);
  PowerToDb(mel_db.data(), mel_db.size());
  const Mfcc mfcc(kMelBands, MfccSettings{kMfccCount});
  result.mfcc.resize(static_cast<std::size_t>(kMfccCount) * frames);
  mfcc.Apply(mel_db.data(), frames, frames, result.mfcc.data(), frames);
  result.onset_env = OnsetStrength(mel_db.data(), kMelBands, frames);
  if (keep_melspec) result.melspec_db = std::move(mel_db);
  mel_db = std::vector<float>();

  // Rhythm.
  const float* env = result.onset_env.data();
  result.onset_peaks = OnsetDetect(env, frames, PeakPickSettings::OnsetDefaults(sr, kHopLength));
  const std::vector<double> tempogram =
      MeanTempogram(env, frames, TempogramWindow(sr, kHopLength, TempoSettings{}.ac_size));
  TempoSettings tempo_settings;
  tempo_settings.start_bpm = settings.start_bpm;
  result.tempo_bpm = TempoFromTempogram(tempogram, sr, kHopLength, tempo_settings);
  BeatTrackSettings beat_settings;
  beat_settings.tempo.start_bpm = result.tempo_bpm;
  BeatTrackResult beats = BeatTrack(env, frames, sr, kHopLength, beat_settings, &tempogram);
  result.beats = std::move(beats.frames);
  result.beats_tempo_bpm = beats.tempo_bpm;
  beat_settings.tempo.start_bpm = settings.start_bpm;
  BeatTrackResult beats_default = BeatTrack(env, frames, sr, kHopLength, beat_settings, &tempogram);
  result.beats_default = std::move(beats_default.frames);
  result.beats_default_tempo_bpm = beats_default.tempo_bpm;
  if (result.beats_default.empty()) {
    log::Warn((settings.source_name.empty() ? std::string("audio") : settings.source_name) +
              ": no onsets (silent?), so no beats");
  }

  // Harmony: tuning, CQT, chroma CENS.
  result.estimated_tuning = tuning.Estimate();
  const ConstantQ cqt(sr, result.estimated_tuning);
  const ChromaCensSettings chroma_settings;
  result.chroma_cens.assign(static_cast<std::size_t>(chroma_settings.n_chroma) * frames, 0.0f);
  const int cqt_frames = cqt.Frames(count);
  Require(cqt_frames == frames, ErrorKind::kInternal, "CQT and STFT frame counts differ");
  cqt.Magnitudes(samples, count, [&](int first_row, int rows, int n, const float* data) {
    AccumulateChroma(data, first_row, rows, n, chroma_settings, result.chroma_cens.data());
  });
  ChromaToCens(result.chroma_cens.data(), frames, chroma_settings);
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
