#include "core/audio/tempo.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>

#include "core/audio/fft.h"
#include "core/audio/window.h"
#include "core/error.h"

namespace choreo::audio {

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

  const std::vector<double> window = PeriodicHann(w);

  // Linear autocorrelation by FFT: any size >= 2w - 1 is exact; a power of two is fastest.
  int n_fft = 1;
  while (n_fft < 2 * w - 1) n_fft *= 2;
  RealFft fft(n_fft);
  AlignedVector<float> column(static_cast<std::size_t>(n_fft), 0.0f);
  AlignedVector<std::complex<float>> spectrum(static_cast<std::size_t>(fft.bins()));
  AlignedVector<float> autocorr(static_cast<std::size_t>(n_fft));
  for (int t = 0; t < frames; ++t) {
    const float* src = padded.data() + t;
    bool any = false;
    for (int m = 0; m < w; ++m) {
      column[m] = static_cast<float>(src[m] * window[m]);
      any = any || column[m] != 0.0f;
    }
    if (!any) continue;  // an all-zero column stays zero
    fft.Forward(column.data(), spectrum.data());
    for (auto& c : spectrum) c = std::complex<float>(std::norm(c), 0.0f);
    fft.Inverse(spectrum.data(), autocorr.data());
    double peak = 0.0;
    for (int l = 0; l < w; ++l) peak = std::max(peak, std::abs(static_cast<double>(autocorr[l])));
    if (peak < std::numeric_limits<double>::min()) continue;
    for (int l = 0; l < w; ++l) mean[l] += autocorr[l] / peak;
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
