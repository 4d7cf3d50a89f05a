#include "core/audio/onset_strength.h"
#include "core/util/simd.h"

#include <algorithm>
#include <cstddef>
#include <string>

#include "core/error.h"

namespace choreo::audio {
namespace {

CHOREO_SIMD_CLONES
void PositiveDifferenceKernel(const float* row, int lag, int count, float* out) {
  for (int j = 0; j < count; ++j) out[j] += std::max(0.0f, row[j + lag] - row[j]);
}

}  // namespace

std::vector<float> OnsetStrength(const float* mel_db, int bands, int frames,
                                 const OnsetStrengthSettings& settings) {
  Require(settings.lag >= 1, ErrorKind::kInvalidInput,
          "onset lag must be >= 1, got " + std::to_string(settings.lag));
  std::vector<float> env(static_cast<std::size_t>(std::max(frames, 0)), 0.0f);
  // env[t] = agg_b max(0, S[b, t - shift + lag] - S[b, t - shift]) for t >= shift.
  const int shift = settings.lag + settings.n_fft / (2 * settings.hop);
  const int first = shift;
  const int count = frames - first;
  if (count <= 0 || bands <= 0) return env;
  const int lag = settings.lag;
  float* out = env.data() + first;
  if (settings.aggregate == OnsetAggregate::kMean) {
    // A float running sum over bands b = 0, 1, ... (numpy's reduction order), then / bands.
    for (int b = 0; b < bands; ++b) {
      PositiveDifferenceKernel(mel_db + static_cast<std::size_t>(b) * frames, lag, count, out);
    }
    const float n = static_cast<float>(bands);
    for (int j = 0; j < count; ++j) out[j] /= n;
  } else {
    std::vector<float> column(bands);
    for (int j = 0; j < count; ++j) {
      for (int b = 0; b < bands; ++b) {
        const float* row = mel_db + static_cast<std::size_t>(b) * frames;
        column[b] = std::max(0.0f, row[j + lag] - row[j]);
      }
      const int mid = bands / 2;
      std::nth_element(column.begin(), column.begin() + mid, column.end());
      float median = column[mid];
      if (bands % 2 == 0) {
        const float below = *std::max_element(column.begin(), column.begin() + mid);
        median = (below + median) / 2.0f;
      }
      out[j] = median;
    }
  }
  return env;
}

}  // namespace choreo::audio
