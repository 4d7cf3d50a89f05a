// Onset strength envelope, as librosa.onset.onset_strength (0.10.2, REFERENCE.md section 2.5)
// with lag 1, max_size 1 and centring: env[t] = aggregate over bands of
// max(0, S[b, t-2] - S[b, t-3]) for t >= 3, and env[0..2] = 0. S is the dB mel spectrogram.
#pragma once

#include <vector>

namespace choreo::audio {

enum class OnsetAggregate { kMean, kMedian };

struct OnsetStrengthSettings {
  int lag = 1;       // >= 1
  int n_fft = 2048;  // of the STFT behind S (for the centring shift)
  int hop = 512;
  OnsetAggregate aggregate = OnsetAggregate::kMean;
};

// mel_db: (bands, frames) row-major. Returns `frames` values, all >= 0.
std::vector<float> OnsetStrength(const float* mel_db, int bands, int frames,
                                 const OnsetStrengthSettings& settings = {});

}  // namespace choreo::audio
