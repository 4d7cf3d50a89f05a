#include "core/audio/mfcc.h"
#include "core/util/simd.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace choreo::audio {
namespace {

// acc[q * block + f] += basis[q * n_mels] * src[f] for every coefficient q, over a block of
// frames, in double: one mel row's contribution to all the coefficients.
CHOREO_SIMD_CLONES
void AccumulateKernel(const double* basis, int n_mels, int n_mfcc, const float* src, int count,
                      int block, double* acc) {
  for (int q = 0; q < n_mfcc; ++q) {
    const double c = basis[static_cast<std::size_t>(q) * n_mels];
    double* a = acc + static_cast<std::size_t>(q) * block;
    for (int f = 0; f < count; ++f) a[f] += c * src[f];
  }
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
  // Per block of frames, every coefficient's accumulator stays in cache while each mel row is
  // read once; each sum still runs over n = 0, 1, ... in order.
  constexpr int kBlock = 64;
  std::vector<double> acc(static_cast<std::size_t>(n_mfcc_) * kBlock);
  for (int t0 = 0; t0 < frames; t0 += kBlock) {
    const int count = std::min(kBlock, frames - t0);
    std::fill(acc.begin(), acc.end(), 0.0);
    for (int n = 0; n < n_mels_; ++n) {
      const float* src = mel_db + static_cast<std::size_t>(n) * stride + t0;
      AccumulateKernel(basis_.data() + n, n_mels_, n_mfcc_, src, count, kBlock, acc.data());
    }
    for (int q = 0; q < n_mfcc_; ++q) {
      float* dst = out + static_cast<std::size_t>(q) * out_stride + t0;
      const double* a = acc.data() + static_cast<std::size_t>(q) * kBlock;
      for (int f = 0; f < count; ++f) dst[f] = static_cast<float>(a[f]);
    }
  }
}

}  // namespace choreo::audio
