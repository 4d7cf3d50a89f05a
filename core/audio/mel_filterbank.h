// Mel filter bank, as librosa.filters.mel (0.10.2, REFERENCE.md section 2.2): Slaney mel scale,
// Slaney area normalisation, float32 weights with librosa's double rounding. Stored sparse: each
// filter is a run of consecutive FFT bins.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

namespace choreo::audio {

struct MelSettings {
  int n_mels = 128;    // 1..512
  double fmin = 0.0;   // Hz, >= 0
  double fmax = -1.0;  // Hz; < 0 means sr / 2
  void Validate(double sample_rate) const;
};

class MelFilterbank {
 public:
  MelFilterbank(double sample_rate, int n_fft, const MelSettings& settings = {});
  int mels() const { return static_cast<int>(first_bin_.size()); }
  int bins() const { return bins_; }
  // Weight of FFT bin k in filter i (0 outside its support).
  float Weight(int mel, int bin) const;

  // mel[i * block + f] = sum_k W[i, k] * power[k * block + f] for a block of frames stored
  // bin-major (k = 0..bins-1, f = 0..block-1). Sums in float over increasing k with every
  // product rounded (no FMA), the order that reproduces librosa's float32 BLAS product.
  void Apply(const float* power, int block, float* mel) const;

 private:
  int bins_;
  std::vector<int> first_bin_;  // per filter
  std::vector<int> offset_;     // per filter, into weights_
  std::vector<int> length_;     // per filter
  std::vector<float> weights_;
};

// librosa.feature.melspectrogram(y, sr, n_fft, hop, power 2): (n_mels, T) row-major, T = 1 + N /
// hop, computed in blocks of frames so the STFT is never held whole. `on_magnitudes`, if set,
// also receives every block of STFT magnitudes (frame-major, n_fft/2 + 1 per frame), e.g. for
// the tuning estimate, in frame order.
using MagnitudeSink = std::function<void(const float* magnitudes, int frames)>;
std::vector<float> MelPowerSpectrogram(const float* samples, std::size_t count, double sample_rate,
                                       int n_fft = 2048, int hop = 512,
                                       const MelSettings& settings = {},
                                       const MagnitudeSink& on_magnitudes = {});

}  // namespace choreo::audio
