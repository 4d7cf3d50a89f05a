#include "core/audio/mel_filterbank.h"
#include "core/util/simd.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <tuple>

#include "core/audio/shared_cache.h"
#include "core/audio/stft.h"
#include "core/error.h"

namespace choreo::audio {
namespace {

constexpr double kSlaneyLinearStep = 200.0 / 3.0;
constexpr double kSlaneyBreakHz = 1000.0;
constexpr double kSlaneyBreakMel = kSlaneyBreakHz / kSlaneyLinearStep;  // 15

double LogStep() {
  return std::log(6.4) / 27.0;
}

double HzToMel(double hz) {
  if (hz >= kSlaneyBreakHz) return kSlaneyBreakMel + std::log(hz / kSlaneyBreakHz) / LogStep();
  return hz / kSlaneyLinearStep;
}

double MelToHz(double mel) {
  if (mel >= kSlaneyBreakMel) return kSlaneyBreakHz * std::exp(LogStep() * (mel - kSlaneyBreakMel));
  return kSlaneyLinearStep * mel;
}

// out[f] += w[j] * power[(first + j) * block + f] for a filter's run of bins, in increasing j.
CHOREO_SIMD_CLONES
void FilterKernel(const float* w, int count, const float* power, int block, float* out) {
  for (int f = 0; f < block; ++f) out[f] = 0.0f;
  for (int j = 0; j < count; ++j) {
    const float weight = w[j];
    const float* p = power + static_cast<std::size_t>(j) * block;
    for (int f = 0; f < block; ++f) {
      const float product = weight * p[f];
      out[f] = out[f] + product;
    }
  }
}

// Filter banks by (rate, n_fft, settings), built once per process: MelPowerSpectrogram runs
// once per song.
std::shared_ptr<const MelFilterbank> CachedFilterbank(double sample_rate, int n_fft,
                                                      const MelSettings& settings) {
  using Key = std::tuple<double, int, int, double, double>;
  static SharedCache<Key, MelFilterbank> cache(64);  // a bank is ~10 KB
  return cache.Get(Key{sample_rate, n_fft, settings.n_mels, settings.fmin, settings.fmax}, [&] {
    return std::make_shared<const MelFilterbank>(sample_rate, n_fft, settings);
  });
}

}  // namespace

void MelSettings::Validate(double sample_rate) const {
  Require(n_mels >= 1 && n_mels <= 512, ErrorKind::kInvalidInput,
          "n_mels must be in 1..512, got " + std::to_string(n_mels));
  const double top = fmax < 0 ? sample_rate / 2 : fmax;
  Require(fmin >= 0 && fmin < top && top <= sample_rate / 2, ErrorKind::kInvalidInput,
          "mel band must satisfy 0 <= fmin < fmax <= sr/2");
}

MelFilterbank::MelFilterbank(double sample_rate, int n_fft, const MelSettings& settings)
    : bins_(n_fft / 2 + 1) {
  settings.Validate(sample_rate);
  const int n_mels = settings.n_mels;
  const double fmax = settings.fmax < 0 ? sample_rate / 2 : settings.fmax;
  // Vertices: numpy.linspace(hz_to_mel(fmin), hz_to_mel(fmax), n_mels + 2) mapped back to Hz.
  const double mel_lo = HzToMel(settings.fmin);
  const double mel_hi = HzToMel(fmax);
  const int vertices = n_mels + 2;
  std::vector<double> hz(vertices);
  const double step = (mel_hi - mel_lo) / (vertices - 1);
  for (int j = 0; j < vertices; ++j) {
    hz[j] = MelToHz(j == vertices - 1 ? mel_hi : j * step + mel_lo);
  }
  // FFT bin centres, numpy.fft.rfftfreq: k * (1 / (n_fft * (1 / sr))).
  std::vector<double> bin_hz(bins_);
  const double spacing = 1.0 / (n_fft * (1.0 / sample_rate));
  for (int k = 0; k < bins_; ++k) bin_hz[k] = k * spacing;

  first_bin_.assign(n_mels, 0);
  offset_.assign(n_mels, 0);
  length_.assign(n_mels, 0);
  for (int i = 0; i < n_mels; ++i) {
    const double lower_width = hz[i + 1] - hz[i];
    const double upper_width = hz[i + 2] - hz[i + 1];
    const double enorm = 2.0 / (hz[i + 2] - hz[i]);
    std::vector<float> row(bins_);
    int first = -1;
    int last = -1;
    for (int k = 0; k < bins_; ++k) {
      const double lower = (bin_hz[k] - hz[i]) / lower_width;
      const double upper = (hz[i + 2] - bin_hz[k]) / upper_width;
      // The triangle is stored as float32, then scaled by the Slaney norm in double and
      // rounded again: librosa's double rounding.
      const float triangle = static_cast<float>(std::max(0.0, std::min(lower, upper)));
      row[k] = static_cast<float>(static_cast<double>(triangle) * enorm);
      if (row[k] != 0.0f) {
        if (first < 0) first = k;
        last = k;
      }
    }
    if (first < 0) {  // an empty filter (fmax above the FFT grid); keep one zero weight
      first = 0;
      last = 0;
    }
    first_bin_[i] = first;
    offset_[i] = static_cast<int>(weights_.size());
    length_[i] = last - first + 1;
    weights_.insert(weights_.end(), row.begin() + first, row.begin() + last + 1);
  }
}

float MelFilterbank::Weight(int mel, int bin) const {
  const int k = bin - first_bin_[mel];
  if (k < 0 || k >= length_[mel]) return 0.0f;
  return weights_[offset_[mel] + k];
}

void MelFilterbank::Apply(const float* power, int block, float* mel) const {
  for (int i = 0; i < mels(); ++i) {
    FilterKernel(weights_.data() + offset_[i], length_[i],
                 power + static_cast<std::size_t>(first_bin_[i]) * block, block,
                 mel + static_cast<std::size_t>(i) * block);
  }
}

std::vector<float> MelPowerSpectrogram(const float* samples, std::size_t count, double sample_rate,
                                       int n_fft, int hop, const MelSettings& settings,
                                       const MagnitudeSink& on_magnitudes) {
  constexpr int kBlock = 64;
  const Stft stft(StftSettings{n_fft, hop, true});
  const std::shared_ptr<const MelFilterbank> bank = CachedFilterbank(sample_rate, n_fft, settings);
  const MelFilterbank& mel = *bank;
  const int frames = FrameCount(count, hop);
  const int bins = stft.bins();
  const int mels = mel.mels();
  std::vector<float> magnitudes(static_cast<std::size_t>(bins) * kBlock);
  std::vector<float> power(static_cast<std::size_t>(bins) * kBlock);
  std::vector<float> block_mel(static_cast<std::size_t>(mels) * kBlock);
  std::vector<float> out(static_cast<std::size_t>(mels) * frames);
  for (int t0 = 0; t0 < frames; t0 += kBlock) {
    const int n = std::min(kBlock, frames - t0);
    stft.Magnitudes(samples, count, t0, n, magnitudes.data());
    if (on_magnitudes) on_magnitudes(magnitudes.data(), n);
    // Power |X|^2 in float (numpy squares the complex64 magnitude), transposed to bin-major.
    // In tiles of 16 bins, so both the reads and the writes stay within a few cache lines.
    if (n < kBlock) std::fill(power.begin(), power.end(), 0.0f);
    constexpr int kTile = 16;
    for (int k0 = 0; k0 < bins; k0 += kTile) {
      const int k1 = std::min(bins, k0 + kTile);
      for (int f = 0; f < n; ++f) {
        const float* m = magnitudes.data() + static_cast<std::size_t>(f) * bins;
        for (int k = k0; k < k1; ++k) power[static_cast<std::size_t>(k) * kBlock + f] = m[k] * m[k];
      }
    }
    mel.Apply(power.data(), kBlock, block_mel.data());
    for (int i = 0; i < mels; ++i) {
      const float* src = block_mel.data() + static_cast<std::size_t>(i) * kBlock;
      std::copy(src, src + n, out.begin() + static_cast<std::ptrdiff_t>(i) * frames + t0);
    }
  }
  return out;
}

}  // namespace choreo::audio
