#include "core/audio/tuning.h"
#include "core/util/simd.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/log.h"

namespace choreo::audio {

TuningEstimator::TuningEstimator(double sample_rate, int n_fft, const TuningSettings& settings)
    : sample_rate_(sample_rate), n_fft_(n_fft), bins_(n_fft / 2 + 1), settings_(settings) {
  Require(settings.resolution > 0 && settings.resolution < 1 && settings.bins_per_octave > 0,
          ErrorKind::kInvalidInput, "tuning resolution must be in (0, 1)");
  const double fmin = std::max(settings.fmin, 0.0);
  const double fmax = std::min(settings.fmax, sample_rate / 2);
  first_bin_ = bins_;
  last_bin_ = -1;
  for (int k = 0; k < bins_; ++k) {
    const double f = k * (1.0 / (n_fft * (1.0 / sample_rate)));
    if (fmin <= f && f < fmax) {
      first_bin_ = std::min(first_bin_, k);
      last_bin_ = std::max(last_bin_, k);
    }
  }
  // The parabolic stencil needs both neighbours.
  first_bin_ = std::max(first_bin_, 1);
  last_bin_ = std::min(last_bin_, bins_ - 2);
}

namespace {

// max(s[0 .. n-1]) as a vector reduction; max is exact, so the order does not change it.
CHOREO_SIMD_CLONES
float ColumnMax(const float* s, int n) {
  float best = s[0];
#pragma omp simd reduction(max : best)
  for (int k = 0; k < n; ++k) best = s[k] > best ? s[k] : best;
  return best;
}

// peak[k] = 1 where z = s * [s > ref] has a local maximum (z[k] > z[k-1] and z[k] >= z[k+1]),
// for k = 1 .. n - 2 of the run s[0 .. n-1].
CHOREO_SIMD_CLONES
void PeakMask(const float* s, int n, float ref, unsigned char* peak) {
  for (int k = 1; k + 1 < n; ++k) {
    const float z0 = s[k - 1] > ref ? s[k - 1] : 0.0f;
    const float z1 = s[k] > ref ? s[k] : 0.0f;
    const float z2 = s[k + 1] > ref ? s[k + 1] : 0.0f;
    peak[k] = static_cast<unsigned char>((z1 > z0) & (z1 >= z2));
  }
}

}  // namespace

void TuningEstimator::Add(const float* magnitudes, int count) {
  if (last_bin_ < first_bin_) return;
  // The stencil reads one bin either side of first_bin_ .. last_bin_.
  const int run = last_bin_ - first_bin_ + 3;
  std::vector<unsigned char> peak(static_cast<std::size_t>(run), 0);
  for (int f = 0; f < count; ++f) {
    const float* s = magnitudes + static_cast<std::size_t>(f) * bins_;
    const float ref = settings_.threshold * ColumnMax(s, bins_);
    PeakMask(s + first_bin_ - 1, run, ref, peak.data());
    for (int k = first_bin_; k <= last_bin_; ++k) {
      if (!peak[k - first_bin_ + 1]) continue;
      // numba's stencil: the float32 sum, then float64 arithmetic.
      const double a = static_cast<double>(s[k + 1] + s[k - 1]) - 2.0 * static_cast<double>(s[k]);
      const double b = static_cast<double>(s[k + 1] - s[k - 1]) / 2.0;
      const float shift = std::abs(b) >= std::abs(a) ? 0.0f : static_cast<float>(-b / a);
      const float avg = (s[k + 1] - s[k - 1]) / 2.0f;
      const float dskew = 0.5f * avg * shift;
      const double pitch = (static_cast<double>(k) + shift) * sample_rate_ / n_fft_;
      pitches_.push_back(static_cast<float>(pitch));
      mags_.push_back(s[k] + dskew);
    }
  }
}

double TuningEstimator::Estimate() const {
  std::vector<float> pitched_mags;
  pitched_mags.reserve(mags_.size());
  for (std::size_t i = 0; i < mags_.size(); ++i) {
    if (pitches_[i] > 0) pitched_mags.push_back(mags_[i]);
  }
  float threshold = 0.0f;
  if (!pitched_mags.empty()) {
    const std::size_t h = pitched_mags.size() / 2;
    std::nth_element(pitched_mags.begin(), pitched_mags.begin() + h, pitched_mags.end());
    threshold = pitched_mags[h];
    if (pitched_mags.size() % 2 == 0) {
      const float below = *std::max_element(pitched_mags.begin(), pitched_mags.begin() + h);
      threshold = (below + threshold) / 2.0f;
    }
  }
  std::vector<float> kept;
  for (std::size_t i = 0; i < mags_.size(); ++i) {
    if (pitches_[i] > 0 && mags_[i] >= threshold) kept.push_back(pitches_[i]);
  }
  return PitchTuning(kept, settings_.resolution, settings_.bins_per_octave);
}

double PitchTuning(const std::vector<float>& frequencies, double resolution, int bins_per_octave) {
  const int n_bins = static_cast<int>(std::ceil(1.0 / resolution));
  std::vector<double> edges(n_bins + 1);
  const double step = 1.0 / n_bins;
  for (int i = 0; i < n_bins; ++i) edges[i] = i * step + -0.5;
  edges[n_bins] = 0.5;
  std::vector<long long> counts(n_bins, 0);
  bool any = false;
  const float octave_ref = static_cast<float>(440.0 / 16);
  for (float f : frequencies) {
    if (!(f > 0)) continue;
    any = true;
    // numpy's float32 mod 1: x - floor(x) rounds the same exact value once, as fmod + 1 does.
    const float x = static_cast<float>(bins_per_octave) * std::log2(f / octave_ref);
    float residual = x - std::floor(x);
    if (residual >= 0.5f) residual -= 1.0f;
    const double r = residual;
    if (r < edges[0] || r > edges[n_bins]) continue;
    // numpy.histogram: [e_i, e_{i+1}), the last bin closed.
    // The bin by arithmetic, then moved onto the edges' exact test.
    int i = std::min(std::max(static_cast<int>((r + 0.5) * n_bins), 0), n_bins - 1);
    while (i > 0 && r < edges[i]) --i;
    while (i < n_bins - 1 && r >= edges[i + 1]) ++i;
    ++counts[i];
  }
  if (!any) {
    log::Debug("tuning: no pitched peaks found, assuming tuning 0");
    return 0.0;
  }
  const int best =
      static_cast<int>(std::max_element(counts.begin(), counts.end()) - counts.begin());
  return edges[best];
}

}  // namespace choreo::audio
