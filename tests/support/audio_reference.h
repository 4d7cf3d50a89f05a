// Test helpers for core/audio: the librosa 0.10.2 reference files of ../shared/refs/librosa/
// (REFERENCE.md section 3), read once and cached, and the measures the tests compare with.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace choreo::audio::testing {

struct Reference {
  std::string name;  // e.g. "vibe_ace_30s.fps60"
  double fps = 0.0;
  double sample_rate = 0.0;
  int frames = 0;
  std::vector<float> audio;        // audio_resampled
  std::vector<float> melspec_db;   // (128, T)
  std::vector<float> mfcc;         // (20, T)
  std::vector<float> onset_env;    // (T,)
  std::vector<float> chroma_cens;  // (12, T)
  std::vector<std::int64_t> onset_peaks, beats, beats_default;
  double tempo = 0.0;
  double tuning = 0.0;
  double beats_tempo = 0.0;
  double beats_default_tempo = 0.0;
};

// Paths of every reference file, sorted; empty without ../shared.
std::vector<std::string> ReferencePaths();
// The reference at `path`, read once per process.
const Reference& LoadReference(const std::string& path);

// F1 of detected against true event frames, each true event matched to at most one detection
// within `tolerance` frames (greedy by distance, as mir_eval).
double F1(const std::vector<std::int64_t>& detected, const std::vector<std::int64_t>& truth,
          double tolerance);
// Mean and minimum over frames of the cosine similarity of the columns of two (rows, T)
// matrices; a pair of all-zero columns counts as 1, one zero column against a non-zero as 0.
struct CosineStats {
  double mean = 0.0;
  double min = 0.0;
};
CosineStats ColumnCosine(const std::vector<float>& a, const std::vector<float>& b, int rows,
                         int frames);
// Max |a - b| over the cells where reference >= max(reference) - range.
double MaxAbsDiffAbove(const std::vector<float>& reference, const std::vector<float>& value,
                       double range);
double MaxAbsDiff(const std::vector<float>& a, const std::vector<float>& b);

// A sine of `seconds` at `freq` and amplitude 0.5, sampled at `sample_rate`.
std::vector<float> Sine(double freq, double sample_rate, double seconds);
// The row of a (rows, frames) matrix with the largest value in column t.
int LoudestRow(const std::vector<float>& matrix, int rows, int frames, int t);

}  // namespace choreo::audio::testing
