// Constant-Q transform magnitudes, as librosa.cqt (0.10.2, REFERENCE.md section 2.10): octave by
// octave from the top, each octave's 36 filters applied as a sparse FFT-domain basis to a
// rectangular-window STFT, and the signal halved in rate (octave_halving.h) between octaves.
// Only one octave's signal and responses are alive at a time, so memory stays ~N/2 floats. The
// filter bases are built once per (rate, tuning, settings) and cached for the process.
#pragma once

#include <complex>
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "core/audio/cqt_filters.h"

namespace choreo::audio {

class ConstantQ {
 public:
  // `tuning` in fractions of a bin (librosa estimate_tuning), shifts fmin by 2^(tuning/bpo).
  ConstantQ(double sample_rate, double tuning, const CqtSettings& settings = {});
  int octaves() const;
  int bins() const { return settings_.n_bins; }
  // Columns of the CQT of n samples: the fewest frames over the octaves (1 + n / hop).
  int Frames(std::size_t n) const;

  // Magnitudes octave by octave, top first: sink(first_row, rows, frames, data) with data
  // (rows x frames) row-major, rows first_row .. first_row + rows - 1 of the (n_bins x frames) CQT.
  using OctaveSink = std::function<void(int first_row, int rows, int frames, const float* data)>;
  void Magnitudes(const float* samples, std::size_t n, const OctaveSink& sink) const;
  // The whole (n_bins x frames) magnitude matrix.
  std::vector<float> Magnitudes(const float* samples, std::size_t n) const;

  double tuned_fmin() const { return fmin_; }

  struct Basis;  // the sparse filters of every octave (cqt.cpp)

 private:
  CqtSettings settings_;
  double sample_rate_;
  double fmin_;
  std::shared_ptr<const Basis> basis_;  // shared by every ConstantQ of the same rate and tuning
};

}  // namespace choreo::audio
