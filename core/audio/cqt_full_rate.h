// Constant-Q transform magnitudes computed at the full sample rate: librosa's filters (the same
// centre frequencies, Hann windows and lengths as ConstantQ, cqt.h) applied as one FFT
// convolution per block of the signal, with no octave halving and no per-frame FFTs.
//
// Why it is faster: librosa takes 1 + N/hop 1024-point FFTs in each of the 7 octaves, because a
// lower octave's hop shrinks with its rate (8 samples at the bottom). Here each block of up to
// ~32 s costs one real FFT; each filter's spectrum is a closed form (a Hann window's transform,
// shifted to the filter's frequency) over a narrow band; and its response at every hop is one
// small inverse FFT of that band folded modulo the frame count (sampling in time = folding in
// frequency).
//
// How close: each row is librosa's filter at the length librosa's octave gives it, on the
// full-rate signal instead of the soxr-halved one, keeping +-band_halfwidth Hann bins where
// librosa keeps the largest 99% of each FFT basis row. Against librosa 0.10.2 (the reference
// files), chroma CENS agrees to a mean per-frame cosine of 0.9999 (tests/core/audio_cqt_test.cpp).
// Use ConstantQ for librosa's exact algorithm.
#pragma once

#include <complex>
#include <cstddef>
#include <functional>
#include <vector>

#include "core/audio/cqt_filters.h"

namespace choreo::audio {

class ComplexFft;

class FullRateCqt {
 public:
  // `tuning` in fractions of a bin (librosa estimate_tuning) shifts fmin by 2^(tuning/bpo).
  // Errors: Error(kInvalidInput) for settings out of range or filters above Nyquist.
  FullRateCqt(double sample_rate, double tuning, const CqtSettings& settings = {});
  int bins() const { return settings_.n_bins; }
  // Columns of the CQT of n samples: 1 + n / hop, as librosa's top octave.
  int Frames(std::size_t n) const { return 1 + static_cast<int>(n / settings_.hop); }
  double tuned_fmin() const { return fmin_; }

  // Magnitudes block by block of frames: sink(first_frame, frames, data) with data
  // (n_bins x frames) row-major. Blocks are in order and cover every frame once; their layout
  // depends only on n, so the output does too. Scratch memory is kept per thread between calls,
  // so the sink must not call Magnitudes itself.
  using BlockSink = std::function<void(int first_frame, int frames, const float* data)>;
  void Magnitudes(const float* samples, std::size_t n, const BlockSink& sink) const;
  // The whole (n_bins x Frames(n)) magnitude matrix.
  std::vector<float> Magnitudes(const float* samples, std::size_t n) const;

 private:
  // One filter at the full rate: a periodic Hann of `period` samples starting at sample
  // `first` (relative to the frame centre), times exp(i omega n).
  struct Row {
    double omega = 0;  // radians per sample
    long long period = 0;
    long long first = 0;
    double scale = 0;  // librosa's L1 norm, l/n_fft factor and 1/sqrt(L_k), combined
  };
  struct Plan;       // how one call cuts its frames into blocks, each row's band (the .cpp)
  struct Workspace;  // scratch buffers kept per thread between calls (the .cpp)
  static Workspace& ThreadWorkspace();
  Plan MakePlan(int frames) const;
  void PlanBands(Plan* plan) const;
  // The block of samples from frame t0 (less the plan's margin) into work.block.
  void FillBlock(const float* samples, std::size_t n, int t0, const Plan& plan,
                 Workspace& work) const;
  // Row k's magnitudes at `count` frames of the block in work.spectrum, into work.out.
  void RowMagnitudes(int k, int count, const Plan& plan, const ComplexFft& inverse,
                     Workspace& work) const;

  CqtSettings settings_;
  double fmin_;
  std::vector<Row> rows_;
  long long reach_before_ = 0;  // samples before a frame centre that some filter reads
  long long reach_after_ = 0;   // samples after it
};

}  // namespace choreo::audio
