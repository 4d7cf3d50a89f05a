// Window functions shared by the STFT, the tempogram and the CQT filters.
#pragma once

#include <cmath>
#include <vector>

namespace choreo::audio {

// scipy.signal.get_window("hann", n, fftbins=True), computed as scipy does (cosine of a linspace
// from -pi to pi over n + 1 points, last point dropped), so the doubles match.
inline std::vector<double> PeriodicHann(int n) {
  std::vector<double> w(n > 0 ? n : 0);
  if (n == 1) w[0] = 1.0;
  if (n <= 1) return w;
  const double step = (M_PI - (-M_PI)) / n;
  for (int i = 0; i < n; ++i) w[i] = (0.0 + 0.5) + 0.5 * std::cos(i * step + -M_PI);
  return w;
}

}  // namespace choreo::audio
