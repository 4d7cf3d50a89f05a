// Short-time Fourier transform magnitudes, as librosa.stft (0.10.2, REFERENCE.md section 2.1):
// periodic Hann window of n_fft samples, center=True with zero padding ("constant"), so frame t
// covers samples [t*hop - n_fft/2, t*hop + n_fft/2) and there are 1 + floor(N / hop) frames.
// Works on any block of frames, so long signals stream through in pieces.
#pragma once

#include <cstddef>
#include <vector>

#include "core/audio/fft.h"

namespace choreo::audio {

struct StftSettings {
  int n_fft = 2048;         // window = FFT length; even, 16..65536
  int hop = 512;            // samples between frames; 1..n_fft
  bool hann_window = true;  // false: rectangular (all-ones) window, as the CQT uses
  void Validate() const;
};

// 1 + floor(samples / hop): the frame count of a centred STFT (librosa).
inline int FrameCount(std::size_t samples, int hop) {
  return 1 + static_cast<int>(samples / static_cast<std::size_t>(hop));
}

class Stft {
 public:
  explicit Stft(const StftSettings& settings = {});
  const StftSettings& settings() const { return settings_; }
  int bins() const { return settings_.n_fft / 2 + 1; }

  // Complex spectra of frames first .. first+count-1 of `samples` (n of them), frame-major:
  // out[f * bins() + k]. Samples outside [0, n) are zero.
  void Spectra(const float* samples, std::size_t n, int first, int count,
               std::complex<float>* out) const;
  // The spectrum of one frame into `spectrum` (bins() values), using `frame` (n_fft floats) as
  // workspace; both from AlignedVector. No copies: for callers that consume bins in place.
  void Spectrum(const float* samples, std::size_t n, int index, float* frame,
                std::complex<float>* spectrum) const;
  // |X| of the same frames, frame-major, rounded to float as numpy's complex64 abs
  // (hypot computed in double).
  void Magnitudes(const float* samples, std::size_t n, int first, int count, float* out) const;

 private:
  // The windowed samples of frame `index` (zero outside [0, n)).
  void Frame(const float* samples, std::size_t n, int index, float* frame) const;

  StftSettings settings_;
  RealFft fft_;
  std::vector<float> window_;  // periodic Hann or ones
};

}  // namespace choreo::audio
