#include "core/audio/stft.h"
#include "core/audio/simd.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/audio/window.h"
#include "core/error.h"

namespace choreo::audio {
namespace {

CHOREO_SIMD_CLONES
void WindowKernel(const float* src, const double* w, int n, float* dst) {
  for (int i = 0; i < n; ++i) dst[i] = static_cast<float>(src[i] * w[i]);
}

// |re + i im| rounded to float, computed in double as numpy's complex64 abs (hypot).
CHOREO_SIMD_CLONES
void MagnitudeKernel(const float* re_im, std::size_t cells, float* dst) {
  for (std::size_t i = 0; i < cells; ++i) {
    const double re = re_im[2 * i];
    const double im = re_im[2 * i + 1];
    dst[i] = static_cast<float>(std::sqrt(re * re + im * im));
  }
}

}  // namespace

void StftSettings::Validate() const {
  Require(n_fft >= 16 && n_fft <= 65536 && n_fft % 2 == 0, ErrorKind::kInvalidInput,
          "STFT n_fft must be even and in 16..65536, got " + std::to_string(n_fft));
  Require(hop >= 1 && hop <= n_fft, ErrorKind::kInvalidInput,
          "STFT hop must be in 1..n_fft, got " + std::to_string(hop));
}

Stft::Stft(const StftSettings& settings)
    : settings_((settings.Validate(), settings)),
      fft_(settings.n_fft),
      window_(static_cast<std::size_t>(settings.n_fft)) {
  const int n = settings_.n_fft;
  const std::vector<double> hann = PeriodicHann(n);
  for (int i = 0; i < n; ++i) window_[i] = settings_.hann_window ? hann[i] : 1.0;
}

void Stft::Spectra(const float* samples, std::size_t n, int first, int count,
                   std::complex<float>* out) const {
  const int n_fft = settings_.n_fft;
  const long long half = n_fft / 2;
  AlignedVector<float> frame(static_cast<std::size_t>(n_fft));
  AlignedVector<std::complex<float>> spectrum(static_cast<std::size_t>(bins()));
  const long long total = static_cast<long long>(n);
  for (int f = 0; f < count; ++f) {
    const long long start = static_cast<long long>(first + f) * settings_.hop - half;
    if (start >= 0 && start + n_fft <= total) {
      const float* src = samples + start;
      if (settings_.hann_window) {
        WindowKernel(src, window_.data(), n_fft, frame.data());
      } else {
        std::copy(src, src + n_fft, frame.begin());
      }
    } else {
      for (int i = 0; i < n_fft; ++i) {
        const long long j = start + i;
        frame[i] = (j >= 0 && j < total) ? static_cast<float>(samples[j] * window_[i]) : 0.0f;
      }
    }
    fft_.Forward(frame.data(), spectrum.data());
    std::complex<float>* dst = out + static_cast<std::size_t>(f) * bins();
    for (int k = 0; k < bins(); ++k) dst[k] = spectrum[k];
  }
}

void Stft::Magnitudes(const float* samples, std::size_t n, int first, int count, float* out) const {
  const int b = bins();
  AlignedVector<std::complex<float>> spectra(static_cast<std::size_t>(b) * 16);
  for (int done = 0; done < count; done += 16) {
    const int chunk = std::min(16, count - done);
    Spectra(samples, n, first + done, chunk, spectra.data());
    const float* re_im = reinterpret_cast<const float*>(spectra.data());
    float* dst = out + static_cast<std::size_t>(done) * b;
    MagnitudeKernel(re_im, static_cast<std::size_t>(chunk) * b, dst);
  }
}

}  // namespace choreo::audio
