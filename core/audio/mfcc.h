// MFCC as librosa.feature.mfcc (0.10.2, REFERENCE.md section 2.4): orthonormal DCT-II along the
// mel axis of a dB mel spectrogram, first n_mfcc coefficients, no liftering.
#pragma once

#include <vector>

namespace choreo::audio {

struct MfccSettings {
  int n_mfcc = 20;  // 1..n_mels
};

class Mfcc {
 public:
  Mfcc(int n_mels, const MfccSettings& settings = {});
  int coefficients() const { return n_mfcc_; }
  // mel_db: (n_mels, frames) row-major with row stride `stride` (>= frames). out: (n_mfcc,
  // frames) with the same stride. Sums in double.
  void Apply(const float* mel_db, int frames, int stride, float* out, int out_stride) const;

 private:
  int n_mels_;
  int n_mfcc_;
  std::vector<double> basis_;  // n_mfcc x n_mels
};

}  // namespace choreo::audio
