#include "core/audio/mfcc.h"
#include "core/audio/simd.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace choreo::audio {
namespace {

// acc[f] += c * src[f] over a block of frames, in double.
CHOREO_SIMD_CLONES
void AccumulateKernel(double c, const float* src, int count, double* acc) {
  for (int f = 0; f < count; ++f) acc[f] += c * src[f];
}

}  // namespace

Mfcc::Mfcc(int n_mels, const MfccSettings& settings) : n_mels_(n_mels), n_mfcc_(settings.n_mfcc) {
  Require(n_mfcc_ >= 1 && n_mfcc_ <= n_mels, ErrorKind::kInvalidInput,
          "n_mfcc must be in 1.." + std::to_string(n_mels) + ", got " + std::to_string(n_mfcc_));
  basis_.resize(static_cast<std::size_t>(n_mfcc_) * n_mels);
  for (int q = 0; q < n_mfcc_; ++q) {
    const double scale = std::sqrt((q == 0 ? 1.0 : 2.0) / n_mels);
    for (int n = 0; n < n_mels; ++n) {
      basis_[static_cast<std::size_t>(q) * n_mels + n] =
          scale * std::cos(M_PI * q * (2.0 * n + 1.0) / (2.0 * n_mels));
    }
  }
}

void Mfcc::Apply(const float* mel_db, int frames, int stride, float* out, int out_stride) const {
  constexpr int kBlock = 64;
  double acc[kBlock];
  for (int t0 = 0; t0 < frames; t0 += kBlock) {
    const int count = std::min(kBlock, frames - t0);
    for (int q = 0; q < n_mfcc_; ++q) {
      for (int f = 0; f < count; ++f) acc[f] = 0.0;
      const double* row = basis_.data() + static_cast<std::size_t>(q) * n_mels_;
      for (int n = 0; n < n_mels_; ++n) {
        const double c = row[n];
        AccumulateKernel(c, mel_db + static_cast<std::size_t>(n) * stride + t0, count, acc);
      }
      float* dst = out + static_cast<std::size_t>(q) * out_stride + t0;
      for (int f = 0; f < count; ++f) dst[f] = static_cast<float>(acc[f]);
    }
  }
}

}  // namespace choreo::audio
