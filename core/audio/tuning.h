// Tuning estimation, as librosa.estimate_tuning (0.10.2, REFERENCE.md section 2.9): piptrack's
// parabolic peak picking on STFT magnitudes (150..4000 Hz, 10% of the column max), then a 0.01-
// resolution histogram of the pitches' deviation from the nearest 1/bins_per_octave step, among
// the peaks whose magnitude reaches the median. Frames stream in through Add().
#pragma once

#include <vector>

namespace choreo::audio {

struct TuningSettings {
  double fmin = 150.0;       // Hz
  double fmax = 4000.0;      // Hz (capped at sr/2)
  float threshold = 0.1f;    // fraction of the column max
  double resolution = 0.01;  // in fractions of a bin; 0 < resolution < 1
  int bins_per_octave = 36;
};

class TuningEstimator {
 public:
  TuningEstimator(double sample_rate, int n_fft, const TuningSettings& settings = {});
  // `count` STFT magnitude frames, frame-major (n_fft/2 + 1 values each).
  void Add(const float* magnitudes, int count);
  // Tuning in fractions of a bin, in [-0.5, 0.5); 0 (with a warning) when no pitch was found.
  double Estimate() const;
  std::size_t candidates() const { return pitches_.size(); }

 private:
  double sample_rate_;
  int n_fft_;
  int bins_;
  int first_bin_;  // first FFT bin with fmin <= f
  int last_bin_;   // last FFT bin with f < fmax
  TuningSettings settings_;
  std::vector<float> pitches_;
  std::vector<float> mags_;
};

// librosa.pitch_tuning on a set of frequencies (Hz).
double PitchTuning(const std::vector<float>& frequencies, double resolution, int bins_per_octave);

}  // namespace choreo::audio
