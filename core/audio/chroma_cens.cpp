#include "core/audio/chroma_cens.h"
#include "core/util/simd.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace choreo::audio {
namespace {

// librosa.filters.cq_to_chroma with fmin = C1 (rotation 0): CQT row k belongs to chroma
// floor(((k mod bpo) + r/2) / r) mod n_chroma, with r = bpo / n_chroma bins per chroma.
int ChromaOfRow(int k, const ChromaCensSettings& s) {
  const int per_chroma = s.bins_per_octave / s.n_chroma;
  const int within = k % s.bins_per_octave;
  return ((within + per_chroma / 2) / per_chroma) % s.n_chroma;
}

CHOREO_SIMD_CLONES
void AddKernel(const float* src, int count, float* dst) {
  for (int t = 0; t < count; ++t) dst[t] += src[t];
}

// out[t] = sum_i h[i] * src[t - i] for t = 0..frames-1, each sum over increasing i (numpy's
// order); vectorised across t.
CHOREO_SIMD_CLONES
void SmoothKernel(const double* src, const double* h, int taps, int frames, double* out) {
  for (int t = 0; t < frames; ++t) out[t] = 0.0;
  for (int i = 0; i < taps; ++i) {
    const double w = h[i];
    const double* x = src - i;
    for (int t = 0; t < frames; ++t) out[t] += w * x[t];
  }
}

}  // namespace

void AccumulateChroma(const float* cqt_rows, int first_row, int rows, int frames,
                      const ChromaCensSettings& s, float* chroma, int chroma_stride) {
  Require(s.n_chroma >= 1 && s.bins_per_octave % s.n_chroma == 0 &&
              (s.bins_per_octave / s.n_chroma) % 2 == 1,
          ErrorKind::kInvalidInput,
          "chroma needs an odd number of CQT bins per chroma (bins_per_octave / n_chroma)");
  for (int r = 0; r < rows; ++r) {
    const int c = ChromaOfRow(first_row + r, s);
    AddKernel(cqt_rows + static_cast<std::size_t>(r) * frames, frames,
              chroma + static_cast<std::size_t>(c) * (chroma_stride > 0 ? chroma_stride : frames));
  }
}

void ChromaToCens(float* chroma, int frames, const ChromaCensSettings& s) {
  const int n = s.n_chroma;
  const float tiny = std::numeric_limits<float>::min();
  // 1. L1 per column (float64 sum, float32 result); columns below tiny stay as they are.
  for (int t = 0; t < frames; ++t) {
    double sum = 0.0;
    for (int c = 0; c < n; ++c) sum += std::abs(chroma[static_cast<std::size_t>(c) * frames + t]);
    if (sum < tiny) continue;
    for (int c = 0; c < n; ++c) {
      float& v = chroma[static_cast<std::size_t>(c) * frames + t];
      v = static_cast<float>(v / sum);
    }
  }
  // 2. Quantise.
  const std::size_t cells = static_cast<std::size_t>(n) * frames;
  for (std::size_t i = 0; i < cells; ++i) {
    const float x = chroma[i];
    chroma[i] = 0.25f * static_cast<float>((x > 0.4f) + (x > 0.2f) + (x > 0.1f) + (x > 0.05f));
  }
  // 3. Smooth with the symmetric Hann of win_len_smooth + 2 points over its sum, zero outside.
  const int taps = s.win_len_smooth + 2;
  std::vector<double> h(taps);
  double h_sum = 0.0;
  // scipy.signal.get_window("hann", taps, fftbins=False): 0.5 + 0.5 cos(linspace(-pi, pi)).
  const double step = (M_PI - (-M_PI)) / (taps - 1);
  for (int i = 0; i < taps; ++i) {
    const double phase = i == taps - 1 ? M_PI : i * step + -M_PI;
    h[i] = (0.0 + 0.5) + 0.5 * std::cos(phase);
    h_sum += h[i];
  }
  for (double& v : h) v /= h_sum;
  const int origin = taps / 2;
  // The row zero-padded by `taps` on each side, so the taps need no bounds test (the added
  // products are +0, which leaves every sum as it was).
  std::vector<double> padded(static_cast<std::size_t>(frames) + 2 * taps, 0.0);
  std::vector<double> row(frames);
  for (int c = 0; c < n; ++c) {
    float* q = chroma + static_cast<std::size_t>(c) * frames;
    std::copy(q, q + frames, padded.begin() + taps);
    SmoothKernel(padded.data() + taps + origin, h.data(), taps, frames, row.data());
    for (int t = 0; t < frames; ++t) q[t] = static_cast<float>(row[t]);
  }
  // 4. L2 per column (float64); columns below tiny stay zero.
  for (int t = 0; t < frames; ++t) {
    double sq = 0.0;
    for (int c = 0; c < n; ++c) {
      const double v = chroma[static_cast<std::size_t>(c) * frames + t];
      sq += v * v;
    }
    const double norm = std::sqrt(sq);
    if (norm < tiny) continue;
    for (int c = 0; c < n; ++c) {
      float& v = chroma[static_cast<std::size_t>(c) * frames + t];
      v = static_cast<float>(v / norm);
    }
  }
}

}  // namespace choreo::audio
