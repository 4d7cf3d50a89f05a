#include "core/audio/peak_pick.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace choreo::audio {

void PeakPickSettings::Validate() const {
  Require(pre_max >= 0 && post_max >= 1 && pre_avg >= 0 && post_avg >= 1 && wait >= 0,
          ErrorKind::kInvalidInput,
          "peak_pick needs pre_max >= 0, post_max >= 1, pre_avg >= 0, post_avg >= 1, wait >= 0");
}

PeakPickSettings PeakPickSettings::OnsetDefaults(double sample_rate, int hop) {
  // Python's float floor division, then numpy.ceil to an integer.
  auto frames = [&](double seconds, double plus) {
    return static_cast<int>(std::ceil(std::floor(seconds * sample_rate / hop) + plus));
  };
  PeakPickSettings s;
  s.pre_max = frames(0.03, 0);
  s.post_max = frames(0.00, 1);
  s.pre_avg = frames(0.10, 0);
  s.post_avg = frames(0.10, 1);
  s.wait = frames(0.03, 0);
  s.delta = 0.07f;
  return s;
}

std::vector<std::int64_t> PeakPick(const float* x, int count, const PeakPickSettings& s) {
  s.Validate();
  std::vector<std::int64_t> peaks;
  if (count <= 0) return peaks;
  auto window_max = [&](int lo, int hi) {  // [lo, hi) clipped
    lo = std::max(lo, 0);
    hi = std::min(hi, count);
    float m = -std::numeric_limits<float>::infinity();
    for (int i = lo; i < hi; ++i) m = std::max(m, x[i]);
    return m;
  };
  auto window_mean = [&](int lo, int hi) {
    lo = std::max(lo, 0);
    hi = std::min(hi, count);
    float sum = 0.0f;  // a float running sum, as the numba kernel
    for (int i = lo; i < hi; ++i) sum += x[i];
    return sum / static_cast<float>(hi - lo);
  };
  int n = 1;
  if (x[0] >= window_max(0, s.post_max) && x[0] >= window_mean(0, s.post_avg) + s.delta) {
    peaks.push_back(0);
    n = s.wait + 1;
  }
  while (n < count) {
    if (x[n] != window_max(n - s.pre_max, n + s.post_max)) {
      ++n;
      continue;
    }
    if (x[n] < window_mean(n - s.pre_avg, n + s.post_avg) + s.delta) {
      ++n;
      continue;
    }
    peaks.push_back(n);
    n += s.wait + 1;
  }
  return peaks;
}

std::vector<std::int64_t> OnsetDetect(const float* env, int count, const PeakPickSettings& s) {
  if (count <= 0) return {};
  std::vector<float> x(env, env + count);
  float lo = std::numeric_limits<float>::infinity();
  float hi = -std::numeric_limits<float>::infinity();
  for (float v : x) {
    if (!std::isfinite(v)) return {};
    lo = std::min(lo, v);
  }
  for (float& v : x) {
    v -= lo;
    hi = std::max(hi, v);
  }
  const float scale = hi + std::numeric_limits<float>::min();
  bool any = false;
  for (float& v : x) {
    v /= scale;
    any = any || v != 0.0f;
  }
  if (!any) return {};
  return PeakPick(x.data(), count, s);
}

}  // namespace choreo::audio
