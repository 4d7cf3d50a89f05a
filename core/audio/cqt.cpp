#include "core/audio/cqt.h"
#include "core/util/simd.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "core/audio/fft.h"
#include "core/audio/octave_halving.h"
#include "core/audio/shared_cache.h"
#include "core/audio/stft.h"
#include "core/audio/window.h"
#include "core/error.h"

namespace choreo::audio {

// One octave's sparse filters in structure-of-arrays form: row r has entries
// offset[r] .. offset[r+1]-1, each a bin (relative to bin_lo) and a complex64 weight.
struct ConstantQ::Basis {
  struct Octave {
    int first_row = 0;
    int rows = 0;
    int n_fft = 0;
    int hop = 0;
    int bin_lo = 0;  // first FFT bin any row uses
    int bin_count = 0;
    std::vector<int> offset;
    std::vector<int> bin;
    std::vector<float> re;
    std::vector<float> im;
    std::vector<double> inv_sqrt_length;  // 1 / sqrt(L_k), L_k at the original rate
  };
  std::vector<Octave> octaves;
};

namespace {

// In-place radix-2 complex FFT in double with a twiddle table (power-of-2 sizes), for the bases.
void FftInPlace(std::vector<std::complex<double>>& a, const std::vector<std::complex<double>>& w) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const std::size_t stride = n / len;
    for (std::size_t i = 0; i < n; i += len) {
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> u = a[i + k];
        const std::complex<double> v = a[i + k + len / 2] * w[k * stride];
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
      }
    }
  }
}

constexpr int kCqtBlock = 32;

// One sparse row times a block of spectra (bin-major re/im): complex64 products summed in bin
// order, as scipy's CSR product.
CHOREO_SIMD_CLONES
void SparseRowKernel(const int* bin, const float* are, const float* aim, int begin, int end,
                     const float* xr, const float* xi, float* acc_re, float* acc_im) {
  for (int f = 0; f < kCqtBlock; ++f) {
    acc_re[f] = 0.0f;
    acc_im[f] = 0.0f;
  }
  for (int e = begin; e < end; ++e) {
    const float ar = are[e];
    const float ai = aim[e];
    const float* br = xr + static_cast<std::size_t>(bin[e]) * kCqtBlock;
    const float* bi = xi + static_cast<std::size_t>(bin[e]) * kCqtBlock;
    for (int f = 0; f < kCqtBlock; ++f) {
      const float pr = ar * br[f] - ai * bi[f];
      const float pi = ar * bi[f] + ai * br[f];
      acc_re[f] = acc_re[f] + pr;
      acc_im[f] = acc_im[f] + pi;
    }
  }
}

// Scale by 1/sqrt(L_k) in double, round to complex64, then |.| as numpy does.
CHOREO_SIMD_CLONES
void ScaledMagnitudeKernel(const float* acc_re, const float* acc_im, double s, int count,
                           float* dst) {
  for (int f = 0; f < count; ++f) {
    const double sre = static_cast<float>(acc_re[f] * s);
    const double sim = static_cast<float>(acc_im[f] * s);
    dst[f] = static_cast<float>(std::sqrt(sre * sre + sim * sim));
  }
}

using BasisKey = std::tuple<double, double, double, int, int, double, double, int>;

std::shared_ptr<const ConstantQ::Basis> BuildBasis(double sample_rate, double fmin,
                                                   const CqtSettings& settings);

}  // namespace

ConstantQ::ConstantQ(double sample_rate, double tuning, const CqtSettings& settings)
    : settings_(settings), sample_rate_(sample_rate) {
  const int bpo = settings.bins_per_octave;
  fmin_ = TunedFmin(settings, tuning);
  static SharedCache<BasisKey, Basis> cache(1024);  // entries are ~40 KB
  const BasisKey key{sample_rate,       fmin_,       settings.fmin,
                     settings.n_bins,   bpo,         settings.filter_scale,
                     settings.sparsity, settings.hop};
  basis_ = cache.Get(key, [&] { return BuildBasis(sample_rate, fmin_, settings); });
}

namespace {

std::shared_ptr<const ConstantQ::Basis> BuildBasis(double sample_rate, double fmin,
                                                   const CqtSettings& settings) {
  const int bpo = settings.bins_per_octave;
  const int n_bins = settings.n_bins;
  const int n_octaves = CqtOctaveCount(settings);
  Require(settings.hop % (1 << (n_octaves - 1)) == 0, ErrorKind::kInvalidInput,
          "CQT hop " + std::to_string(settings.hop) + " must be divisible by 2^" +
              std::to_string(n_octaves - 1));
  const std::vector<CqtFilter> filters = CqtFilterSet(sample_rate, fmin, settings);

  auto basis = std::make_shared<ConstantQ::Basis>();
  double sr = sample_rate;
  int hop = settings.hop;
  for (int i = 0; i < n_octaves; ++i) {
    ConstantQ::Basis::Octave oct;
    const int hi = n_bins - bpo * i;  // one past the octave's last row
    const int lo = std::max(0, hi - bpo);
    oct.first_row = lo;
    oct.rows = hi - lo;
    oct.hop = hop;
    double max_len = 0.0;
    for (int k = lo; k < hi; ++k) max_len = std::max(max_len, filters[k].octave_length);
    const int n_fft = 1 << static_cast<int>(std::ceil(std::log2(max_len)));
    oct.n_fft = n_fft;
    std::vector<std::complex<double>> twiddle(n_fft / 2);
    for (int k = 0; k < n_fft / 2; ++k) twiddle[k] = std::polar(1.0, -2.0 * M_PI * k / n_fft);
    const float rate_scale = static_cast<float>(std::sqrt(sample_rate / sr));
    std::vector<std::vector<std::pair<int, std::complex<float>>>> rows;
    for (int k = lo; k < hi; ++k) {
      const CqtFilter& filter = filters[k];
      const double len = filter.octave_length;
      // Time-domain filter at the octave's positions, periodic Hann, L1 norm.
      const long long n_first = filter.octave_first;
      const int count = static_cast<int>(filter.octave_count);
      const std::vector<double> hann = PeriodicHann(count);
      std::vector<std::complex<double>> sig(count);
      double l1 = 0.0;
      for (int j = 0; j < count; ++j) {
        const double angle = static_cast<double>(n_first + j) * 2 * M_PI * filter.frequency / sr;
        sig[j] = std::complex<double>(std::cos(angle), std::sin(angle)) * hann[j];
        l1 += std::abs(sig[j]);
      }
      // Centre in n_fft zeros, round to complex64, scale by len / n_fft (double, rounded again).
      std::vector<std::complex<double>> padded(n_fft, 0.0);
      const int left = (n_fft - count) / 2;
      const double renorm = len / static_cast<double>(n_fft);
      for (int j = 0; j < count; ++j) {
        const std::complex<float> c64(sig[j] / l1);
        padded[left + j] =
            std::complex<double>(std::complex<float>(std::complex<double>(c64) * renorm));
      }
      FftInPlace(padded, twiddle);
      const int half = n_fft / 2 + 1;
      // Sparsify: drop the smallest entries that together hold < sparsity of the L1 mass.
      std::vector<double> mags(half);
      double norm = 0.0;
      for (int j = 0; j < half; ++j) {
        mags[j] = std::abs(padded[j]);
        norm += mags[j];
      }
      std::vector<double> sorted = mags;
      std::sort(sorted.begin(), sorted.end());
      double cumulative = 0.0;
      int threshold_index = 0;
      for (int j = 0; j < half; ++j) {
        cumulative += sorted[j] / norm;
        if (!(cumulative < settings.sparsity)) {
          threshold_index = j;
          break;
        }
      }
      const double keep_from = sorted[threshold_index];
      std::vector<std::pair<int, std::complex<float>>> row;
      for (int j = 0; j < half; ++j) {
        if (mags[j] >= keep_from) {
          const std::complex<float> v(padded[j]);
          row.emplace_back(j, std::complex<float>(v.real() * rate_scale, v.imag() * rate_scale));
        }
      }
      rows.push_back(std::move(row));
      oct.inv_sqrt_length.push_back(1.0 / std::sqrt(filter.length));
    }
    int bin_lo = n_fft;
    int bin_hi = -1;
    for (const auto& row : rows) {
      for (const auto& entry : row) {
        bin_lo = std::min(bin_lo, entry.first);
        bin_hi = std::max(bin_hi, entry.first);
      }
    }
    oct.bin_lo = bin_lo;
    oct.bin_count = bin_hi - bin_lo + 1;
    for (const auto& row : rows) {
      oct.offset.push_back(static_cast<int>(oct.bin.size()));
      for (const auto& entry : row) {
        oct.bin.push_back(entry.first - bin_lo);
        oct.re.push_back(entry.second.real());
        oct.im.push_back(entry.second.imag());
      }
    }
    oct.offset.push_back(static_cast<int>(oct.bin.size()));
    basis->octaves.push_back(std::move(oct));
    if (hop % 2 == 0) {
      hop /= 2;
      sr /= 2.0;
    }
  }
  return basis;
}

}  // namespace

int ConstantQ::octaves() const {
  return static_cast<int>(basis_->octaves.size());
}

int ConstantQ::Frames(std::size_t n) const {
  int frames = FrameCount(n, basis_->octaves[0].hop);
  std::size_t len = n;
  for (const Basis::Octave& oct : basis_->octaves) {
    frames = std::min(frames, FrameCount(len, oct.hop));
    len = (len + 1) / 2;
  }
  return frames;
}

void ConstantQ::Magnitudes(const float* samples, std::size_t n, const OctaveSink& sink) const {
  const int frames = Frames(n);
  constexpr int kBlock = kCqtBlock;
  std::vector<float> current;
  const float* y = samples;
  std::size_t len = n;
  std::vector<float> out;
  std::vector<float> xr, xi;  // the block's used bins, bin-major: [bin][frame]
  AlignedVector<float> frame;
  AlignedVector<std::complex<float>> spectrum;
  const std::size_t octave_count = basis_->octaves.size();
  for (std::size_t i = 0; i < octave_count; ++i) {
    const Basis::Octave& oct = basis_->octaves[i];
    const Stft stft(StftSettings{oct.n_fft, oct.hop, false});
    frame.resize(static_cast<std::size_t>(oct.n_fft));
    spectrum.resize(static_cast<std::size_t>(stft.bins()));
    xr.assign(static_cast<std::size_t>(oct.bin_count) * kBlock, 0.0f);
    xi.assign(static_cast<std::size_t>(oct.bin_count) * kBlock, 0.0f);
    out.resize(static_cast<std::size_t>(oct.rows) * frames);
    for (int t0 = 0; t0 < frames; t0 += kBlock) {
      const int count = std::min(kBlock, frames - t0);
      for (int f = 0; f < count; ++f) {
        stft.Spectrum(y, len, t0 + f, frame.data(), spectrum.data());
        const std::complex<float>* x = spectrum.data() + oct.bin_lo;
        for (int j = 0; j < oct.bin_count; ++j) {
          xr[static_cast<std::size_t>(j) * kBlock + f] = x[j].real();
          xi[static_cast<std::size_t>(j) * kBlock + f] = x[j].imag();
        }
      }
      for (int r = 0; r < oct.rows; ++r) {
        float acc_re[kBlock];
        float acc_im[kBlock];
        SparseRowKernel(oct.bin.data(), oct.re.data(), oct.im.data(), oct.offset[r],
                        oct.offset[r + 1], xr.data(), xi.data(), acc_re, acc_im);
        ScaledMagnitudeKernel(acc_re, acc_im, oct.inv_sqrt_length[r], count,
                              out.data() + static_cast<std::size_t>(r) * frames + t0);
      }
    }
    sink(oct.first_row, oct.rows, frames, out.data());
    if (i + 1 < octave_count) {
      std::vector<float> next = HalveSampleRate(y, len);
      current.swap(next);
      y = current.data();
      len = current.size();
    }
  }
}

std::vector<float> ConstantQ::Magnitudes(const float* samples, std::size_t n) const {
  const int frames = Frames(n);
  std::vector<float> all(static_cast<std::size_t>(settings_.n_bins) * frames);
  Magnitudes(samples, n, [&](int first_row, int rows, int count, const float* data) {
    std::copy(data, data + static_cast<std::size_t>(rows) * count,
              all.begin() + static_cast<std::ptrdiff_t>(first_row) * count);
  });
  return all;
}

}  // namespace choreo::audio
