#include "core/audio/cqt.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "core/audio/octave_halving.h"
#include "core/audio/stft.h"
#include "core/audio/window.h"
#include "core/error.h"

namespace choreo::audio {
namespace {

// In-place radix-2 complex FFT in double, for building the filter bases (power-of-2 sizes only).
void FftInPlace(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double angle = -2.0 * M_PI / static_cast<double>(len);
    for (std::size_t i = 0; i < n; i += len) {
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> w(std::cos(angle * k), std::sin(angle * k));
        const std::complex<double> u = a[i + k];
        const std::complex<double> v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
      }
    }
  }
}

}  // namespace

ConstantQ::ConstantQ(double sample_rate, double tuning, const CqtSettings& settings)
    : settings_(settings), sample_rate_(sample_rate) {
  const int bpo = settings.bins_per_octave;
  const int n_bins = settings.n_bins;
  Require(bpo >= 1 && n_bins >= 2 && settings.fmin > 0 && settings.filter_scale > 0 &&
              settings.sparsity >= 0 && settings.sparsity < 1 && settings.hop >= 1,
          ErrorKind::kInvalidInput, "invalid CQT settings");
  fmin_ = settings.fmin * std::pow(2.0, tuning / bpo);
  const int n_octaves = (n_bins + bpo - 1) / bpo;
  Require(settings.hop % (1 << (n_octaves - 1)) == 0, ErrorKind::kInvalidInput,
          "CQT hop " + std::to_string(settings.hop) + " must be divisible by 2^" +
              std::to_string(n_octaves - 1));

  // Frequencies (2^o * 2^(b/bpo)) * fmin and their relative bandwidths alpha_k.
  std::vector<double> freqs(n_bins);
  for (int k = 0; k < n_bins; ++k) {
    const int o = k / bpo;
    const int b = k % bpo;
    freqs[k] = (std::pow(2.0, o) * std::pow(2.0, static_cast<double>(b) / bpo)) * fmin_;
  }
  std::vector<double> logf(n_bins);
  for (int k = 0; k < n_bins; ++k) logf[k] = std::log2(freqs[k]);
  std::vector<double> q(n_bins);
  for (int k = 0; k < n_bins; ++k) {
    double local_bpo;
    if (k == 0) {
      local_bpo = 1.0 / (logf[1] - logf[0]);
    } else if (k == n_bins - 1) {
      local_bpo = 1.0 / (logf[k] - logf[k - 1]);
    } else {
      local_bpo = 2.0 / (logf[k + 1] - logf[k - 1]);
    }
    const double r = std::pow(2.0, 2.0 / local_bpo);
    const double alpha = (r - 1) / (r + 1);
    q[k] = settings.filter_scale / alpha;
  }
  // The Hann window's equivalent noise bandwidth, tabulated by librosa.
  constexpr double kHannBandwidth = 1.50018310546875;
  double cutoff = 0.0;
  for (int k = 0; k < n_bins; ++k) {
    cutoff = std::max(cutoff, freqs[k] * (1 + 0.5 * kHannBandwidth / q[k]));
  }
  Require(cutoff <= sample_rate / 2, ErrorKind::kInvalidInput,
          "CQT top filter (" + std::to_string(cutoff) + " Hz) exceeds the Nyquist frequency");

  double sr = sample_rate;
  int hop = settings.hop;
  for (int i = 0; i < n_octaves; ++i) {
    Octave oct;
    const int hi = n_bins - bpo * i;  // one past the octave's last row
    const int lo = std::max(0, hi - bpo);
    oct.first_row = lo;
    oct.hop = hop;
    std::vector<double> lengths(hi - lo);
    double max_len = 0.0;
    for (int k = lo; k < hi; ++k) {
      lengths[k - lo] = q[k] * sr / freqs[k];
      max_len = std::max(max_len, lengths[k - lo]);
    }
    const int n_fft = 1 << static_cast<int>(std::ceil(std::log2(max_len)));
    oct.n_fft = n_fft;
    const float rate_scale = static_cast<float>(std::sqrt(sample_rate / sr));
    for (int k = lo; k < hi; ++k) {
      const double len = lengths[k - lo];
      // Time-domain filter on n = floor(-len/2) .. floor(len/2) - 1, periodic Hann, L1 norm.
      const long long n_first = static_cast<long long>(std::floor(-len / 2));
      const long long n_end = static_cast<long long>(std::floor(len / 2));
      const int count = static_cast<int>(n_end - n_first);
      const std::vector<double> hann = PeriodicHann(count);
      std::vector<std::complex<double>> sig(count);
      double l1 = 0.0;
      for (int j = 0; j < count; ++j) {
        const double angle = static_cast<double>(n_first + j) * 2 * M_PI * freqs[k] / sr;
        sig[j] = std::complex<double>(std::cos(angle), std::sin(angle)) * hann[j];
        l1 += std::abs(sig[j]);
      }
      // Centre in n_fft zeros, round to complex64, scale by len / n_fft (double, rounded again).
      std::vector<std::complex<double>> padded(n_fft, 0.0);
      const int left = (n_fft - count) / 2;
      const double renorm = len / static_cast<double>(n_fft);
      for (int j = 0; j < count; ++j) {
        const std::complex<float> c64(sig[j] / l1);
        const std::complex<double> scaled = std::complex<double>(c64) * renorm;
        padded[left + j] = std::complex<double>(std::complex<float>(scaled));
      }
      FftInPlace(padded);
      const int half = n_fft / 2 + 1;
      // Sparsify: drop the smallest entries that together hold < sparsity of the L1 mass.
      std::vector<double> mags(half);
      for (int j = 0; j < half; ++j) mags[j] = std::abs(padded[j]);
      double norm = 0.0;
      for (double m : mags) norm += m;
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
      SparseRow row;
      for (int j = 0; j < half; ++j) {
        if (mags[j] >= keep_from) {
          const std::complex<float> v(padded[j]);
          row.bins.push_back(j);
          row.values.emplace_back(v.real() * rate_scale, v.imag() * rate_scale);
        }
      }
      oct.rows.push_back(std::move(row));
      // Scale of the final response: the filter length at the original rate.
      oct.inv_sqrt_length.push_back(1.0 / std::sqrt(q[k] * sample_rate / freqs[k]));
    }
    octaves_.push_back(std::move(oct));
    if (hop % 2 == 0) {
      hop /= 2;
      sr /= 2.0;
    }
  }
}

int ConstantQ::Frames(std::size_t n) const {
  int frames = FrameCount(n, octaves_[0].hop);
  std::size_t len = n;
  for (const Octave& oct : octaves_) {
    frames = std::min(frames, FrameCount(len, oct.hop));
    len = (len + 1) / 2;
  }
  return frames;
}

void ConstantQ::Magnitudes(const float* samples, std::size_t n, const OctaveSink& sink) const {
  const int frames = Frames(n);
  std::vector<float> current;
  const float* y = samples;
  std::size_t len = n;
  constexpr int kBlock = 32;
  for (std::size_t i = 0; i < octaves_.size(); ++i) {
    const Octave& oct = octaves_[i];
    StftSettings stft_settings;
    stft_settings.n_fft = oct.n_fft;
    stft_settings.hop = oct.hop;
    stft_settings.hann_window = false;
    const Stft stft(stft_settings);
    const int bins = stft.bins();
    const int rows = static_cast<int>(oct.rows.size());
    std::vector<float> out(static_cast<std::size_t>(rows) * frames);
    AlignedVector<std::complex<float>> spectra(static_cast<std::size_t>(bins) * kBlock);
    for (int t0 = 0; t0 < frames; t0 += kBlock) {
      const int count = std::min(kBlock, frames - t0);
      stft.Spectra(y, len, t0, count, spectra.data());
      for (int r = 0; r < rows; ++r) {
        const SparseRow& row = oct.rows[r];
        const std::size_t entries = row.bins.size();
        for (int f = 0; f < count; ++f) {
          const std::complex<float>* x = spectra.data() + static_cast<std::size_t>(f) * bins;
          float re = 0.0f;
          float im = 0.0f;
          for (std::size_t e = 0; e < entries; ++e) {
            const std::complex<float> a = row.values[e];
            const std::complex<float> b = x[row.bins[e]];
            const float pr = a.real() * b.real() - a.imag() * b.imag();
            const float pi = a.real() * b.imag() + a.imag() * b.real();
            re += pr;
            im += pi;
          }
          const double s = oct.inv_sqrt_length[r];
          const double sre = static_cast<float>(re * s);
          const double sim = static_cast<float>(im * s);
          out[static_cast<std::size_t>(r) * frames + t0 + f] =
              static_cast<float>(std::sqrt(sre * sre + sim * sim));
        }
      }
    }
    sink(oct.first_row, rows, frames, out.data());
    if (i + 1 < octaves_.size()) {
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
