#include "core/audio/tempo.h"
#include "core/util/simd.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>

#include "core/audio/fft.h"
#include "core/audio/window.h"
#include "core/error.h"

namespace choreo::audio {
namespace {

// sum[k] += |X_k|^2 * scale, in double.
CHOREO_SIMD_CLONES
void AddPowerKernel(const float* re_im, int bins, double scale, double* sum) {
  for (int k = 0; k < bins; ++k) {
    const double re = re_im[2 * k];
    const double im = re_im[2 * k + 1];
    sum[k] += (re * re + im * im) * scale;
  }
}

// column = src * window in float (within an ulp of librosa's float64 product) and its energy,
// sum column^2, in double in kPartials interleaved partial sums (a fixed order) so it vectorises.
constexpr int kPartials = 8;

CHOREO_SIMD_CLONES
double WindowKernel(const float* src, const float* window, int w, float* column) {
  for (int m = 0; m < w; ++m) column[m] = src[m] * window[m];
  double partial[kPartials] = {};
  int m = 0;
  for (; m + kPartials <= w; m += kPartials) {
    for (int l = 0; l < kPartials; ++l) {
      const double u = column[m + l];
      partial[l] += u * u;
    }
  }
  for (int l = 0; m < w; ++m, ++l) partial[l] += static_cast<double>(column[m]) * column[m];
  double energy = 0.0;
  for (double p : partial) energy += p;
  return energy;
}

}  // namespace

void TempoSettings::Validate() const {
  Require(start_bpm > 0 && std::isfinite(start_bpm), ErrorKind::kInvalidInput,
          "start_bpm must be positive, got " + std::to_string(start_bpm));
  Require(std_bpm > 0 && ac_size > 0, ErrorKind::kInvalidInput,
          "tempo std_bpm and ac_size must be positive");
}

int TempogramWindow(double sample_rate, int hop, double ac_size) {
  return static_cast<int>(static_cast<long long>(ac_size * sample_rate) / hop);
}

double LagToBpm(int lag, double sample_rate, int hop) {
  if (lag == 0) return std::numeric_limits<double>::infinity();
  return 60.0 * sample_rate / (static_cast<double>(hop) * lag);
}

std::vector<double> MeanTempogram(const float* env, int frames, int win_length) {
  Require(win_length >= 2, ErrorKind::kInvalidInput,
          "tempogram window must be >= 2 frames, got " + std::to_string(win_length));
  std::vector<double> mean(static_cast<std::size_t>(win_length), 0.0);
  if (frames <= 0) return mean;
  const int w = win_length;
  const int pad = w / 2;
  // The envelope padded by `pad` values per side with numpy's linear ramp to 0 (float).
  std::vector<float> padded(static_cast<std::size_t>(frames) + 2 * pad, 0.0f);
  const double left_step = static_cast<double>(env[0]) / pad;
  const double right_step = static_cast<double>(env[frames - 1]) / pad;
  for (int i = 0; i < pad; ++i) {
    padded[i] = static_cast<float>(i * left_step);
    padded[static_cast<std::size_t>(pad) + frames + i] =
        static_cast<float>((pad - 1 - i) * right_step);
  }
  std::copy(env, env + frames, padded.begin() + pad);

  const std::vector<double> hann = PeriodicHann(w);
  const std::vector<float> window(hann.begin(), hann.end());

  // Linear autocorrelation by FFT: any size >= 2w - 1 is exact; a power of two is fastest.
  // The mean of the normalised columns is linear in their power spectra, so it needs one
  // inverse FFT in all: mean = IFFT(sum_t |U_t|^2 / a_t[0]) / T, with a_t[0] = sum_m u_t[m]^2
  // (librosa divides by the column max, which is the lag-0 value).
  int n_fft = 1;
  while (n_fft < 2 * w - 1) n_fft *= 2;
  const RealFft fft(n_fft);
  AlignedVector<float> column(static_cast<std::size_t>(n_fft), 0.0f);
  AlignedVector<std::complex<float>> spectrum(static_cast<std::size_t>(fft.bins()));
  std::vector<double> power_sum(static_cast<std::size_t>(fft.bins()), 0.0);
  for (int t = 0; t < frames; ++t) {
    const double energy = WindowKernel(padded.data() + t, window.data(), w, column.data());
    if (energy < std::numeric_limits<double>::min()) continue;  // an all-zero column stays 0
    fft.Forward(column.data(), spectrum.data());
    const double inv = 1.0 / energy;
    AddPowerKernel(reinterpret_cast<const float*>(spectrum.data()), fft.bins(), inv,
                   power_sum.data());
  }
  // Inverse real DFT of the (real, even) summed power spectrum, in double, lags 0..w-1.
  std::vector<double> cos_table(static_cast<std::size_t>(n_fft));
  for (int i = 0; i < n_fft; ++i) cos_table[i] = std::cos(2.0 * M_PI * i / n_fft);
  const int half = n_fft / 2;
  const std::size_t mask = static_cast<std::size_t>(n_fft) - 1;  // n_fft is a power of two
  for (int l = 0; l < w; ++l) {
    double acc = power_sum[0] + power_sum[half] * ((l % 2) ? -1.0 : 1.0);
    std::size_t index = 0;
    for (int k = 1; k < half; ++k) {
      index = (index + static_cast<std::size_t>(l)) & mask;  // k * l mod n_fft
      acc += 2.0 * power_sum[k] * cos_table[index];
    }
    mean[l] = acc / n_fft;
  }
  for (double& v : mean) v /= frames;
  return mean;
}

double TempoFromTempogram(const std::vector<double>& g, double sample_rate, int hop,
                          const TempoSettings& settings) {
  settings.Validate();
  const int w = static_cast<int>(g.size());
  const double log_start = std::log2(settings.start_bpm);
  int best = 0;
  double best_score = -std::numeric_limits<double>::infinity();
  bool limit_reached = settings.max_tempo <= 0;
  for (int l = 0; l < w; ++l) {
    const double bpm = LagToBpm(l, sample_rate, hop);
    // max_tempo: every lag before the first one slower than max_tempo is excluded.
    if (!limit_reached && bpm < settings.max_tempo) limit_reached = true;
    if (!limit_reached) continue;
    const double z = (std::log2(bpm) - log_start) / settings.std_bpm;
    const double score = std::log1p(1e6 * g[l]) + (-0.5 * z * z);
    if (score > best_score) {
      best_score = score;
      best = l;
    }
  }
  return LagToBpm(best, sample_rate, hop);
}

double EstimateTempo(const float* env, int frames, double sample_rate, int hop,
                     const TempoSettings& settings) {
  const int w = TempogramWindow(sample_rate, hop, settings.ac_size);
  return TempoFromTempogram(MeanTempogram(env, frames, w), sample_rate, hop, settings);
}

}  // namespace choreo::audio
