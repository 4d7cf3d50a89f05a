// Music analysis from samples already at the analysis rate (fps * 512 Hz): the librosa 0.10.2
// chain of ../shared/REFERENCE.md section 2, and the paper's 34-value feature matrix.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/audio/music_features.h"

namespace choreo::audio {

// How chroma CENS gets its constant-Q transform.
enum class CqtAlgorithm {
  kFullRate,        // FullRateCqt: one FFT per ~32 s block; chroma within 0.9999 cosine of librosa
  kLibrosaOctaves,  // ConstantQ: librosa's octave-by-octave algorithm; chroma as librosa's
};

// "full-rate" and "librosa", in CqtAlgorithm order: how the CLI's --cqt and the database
// manifest spell them.
const std::vector<std::string>& CqtAlgorithmNames();
const char* CqtAlgorithmName(CqtAlgorithm algorithm);
// The algorithm a name spells; Error(kUsage) naming the choices otherwise.
CqtAlgorithm ParseCqtAlgorithm(const std::string& name);
// The frame rates analysis runs at: 60 (AIST++'s) and 30. Error(kUsage) naming `option` (the
// caller's spelling: "--fps", "fps") and the value otherwise.
void RequireAnalysisFps(double fps, const std::string& option);

struct AnalysisSettings {
  double fps = 60.0;         // 60 (30720 Hz) or 30 (15360 Hz); hop is always 512 samples
  double start_bpm = 120.0;  // the tempo prior's centre for beat tracking (librosa's default)
  // > 0: track beats at this known tempo (librosa beat_track's `bpm`) instead of estimating it;
  // `beats_default` and the features' beats then use it. 0: estimate (the default).
  double fixed_bpm = 0.0;
  CqtAlgorithm cqt = CqtAlgorithm::kFullRate;
  std::string source_name;  // names the input in warnings (e.g. the file); may be empty
};

// Sample rate analysis runs at: fps * 512.
inline double AnalysisSampleRate(double fps) {
  return fps * 512.0;
}

inline constexpr int kHopLength = 512;
inline constexpr int kMelBands = 128;

// Every librosa output of ../shared/refs/librosa/*.h5 (what `choreo analyze` writes). Matrices are
// row-major (n_features, frame_count), as librosa lays them out.
struct AnalysisResult {
  double sample_rate = 0.0;
  std::size_t sample_count = 0;
  int frame_count = 0;                      // T = 1 + sample_count / 512
  std::vector<float> melspec_db;            // (128, T); empty unless keep_melspec
  std::vector<float> mfcc;                  // (20, T)
  std::vector<float> onset_env;             // (T,)
  std::vector<std::int64_t> onset_peaks;    // frame indices, ascending
  std::vector<float> chroma_cens;           // (12, T)
  double estimated_tuning = 0.0;            // fractions of a CQT bin (1/36 octave)
  double tempo_bpm = 0.0;                   // feature.tempo(env, start_bpm) (120 for silence)
  std::vector<std::int64_t> beats;          // beat_track(env, start_bpm = tempo_bpm)
  double beats_tempo_bpm = 0.0;             // the tempo that beat_track returned with it
  std::vector<std::int64_t> beats_default;  // beat_track(env, start_bpm = settings.start_bpm)
  double beats_default_tempo_bpm = 0.0;     // 0 for silence
};

// CPU time of each stage of Analyze on the calling thread, in seconds (bench/audio_bench.cpp).
struct AnalysisTimings {
  double spectrogram = 0;  // STFT, mel filter bank and piptrack candidates, one pass
  double mfcc = 0;         // power_to_db and the DCT
  double onset = 0;        // onset envelope and peak picking
  double tempo = 0;        // tempogram and tempo
  double beats = 0;        // both beat tracks
  double tuning = 0;       // the tuning estimate from the candidates
  double cqt = 0;          // CQT (filters, octave halving, responses) folded to chroma
  double cens = 0;         // chroma CENS
};

// The whole chain. Errors: Error(kInvalidInput) for no samples, NaN/Inf samples or settings out
// of range. Silence gives empty beat lists and a warning.
AnalysisResult Analyze(const float* samples, std::size_t count, const AnalysisSettings& settings,
                       bool keep_melspec = false, AnalysisTimings* timings = nullptr);

// The CQT stage of Analyze (timed as `cqt`): the 252-bin CQT of `count` samples at
// `sample_rate` with `tuning`, folded to 12 pitch classes (12, 1 + count / 512), before CENS.
std::vector<float> CqtChroma(const float* samples, std::size_t count, double sample_rate,
                             double tuning, CqtAlgorithm algorithm);

// The paper's per-frame matrix and beats from a full analysis: beat_frames = beats_default.
MusicFeatures ToMusicFeatures(const AnalysisResult& analysis, double fps);

// Features and beats of mono samples at AnalysisSampleRate(settings.fps). Silence gives an empty
// beat list (and a warning); NaN/Inf samples are Error(kInvalidInput).
MusicFeatures AnalyzeSamples(const float* samples, std::size_t count,
                             const AnalysisSettings& settings);

}  // namespace choreo::audio
