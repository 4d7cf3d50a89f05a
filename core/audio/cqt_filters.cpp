#include "core/audio/cqt_filters.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace choreo::audio {

double TunedFmin(const CqtSettings& settings, double tuning) {
  Require(settings.bins_per_octave >= 1 && settings.fmin > 0 && std::isfinite(tuning),
          ErrorKind::kInvalidInput, "invalid CQT settings or tuning");
  return settings.fmin * std::pow(2.0, tuning / settings.bins_per_octave);
}

int CqtOctaveCount(const CqtSettings& settings) {
  return (settings.n_bins + settings.bins_per_octave - 1) / settings.bins_per_octave;
}

std::vector<CqtFilter> CqtFilterSet(double sample_rate, double tuned_fmin,
                                    const CqtSettings& settings) {
  const int bpo = settings.bins_per_octave;
  const int n_bins = settings.n_bins;
  Require(bpo >= 1 && n_bins >= 2 && settings.fmin > 0 && tuned_fmin > 0 &&
              settings.filter_scale > 0 && settings.sparsity >= 0 && settings.sparsity < 1 &&
              settings.band_halfwidth > 0 && settings.band_halfwidth <= 64 && settings.hop >= 1 &&
              sample_rate > 0,
          ErrorKind::kInvalidInput, "invalid CQT settings");
  // Frequencies (2^o * 2^(b/bpo)) * fmin, with librosa's operation order.
  std::vector<CqtFilter> filters(n_bins);
  std::vector<double> logf(n_bins);
  for (int k = 0; k < n_bins; ++k) {
    filters[k].frequency =
        (std::pow(2.0, k / bpo) * std::pow(2.0, static_cast<double>(k % bpo) / bpo)) * tuned_fmin;
    logf[k] = std::log2(filters[k].frequency);
  }
  // Relative bandwidths from the local bins per octave (one-sided at the ends).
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
    filters[k].q = settings.filter_scale / ((r - 1) / (r + 1));
    filters[k].length = filters[k].q * sample_rate / filters[k].frequency;
    filters[k].octave = (n_bins - 1 - k) / bpo;
    double octave_rate = sample_rate;
    for (int i = 0; i < filters[k].octave; ++i) octave_rate /= 2.0;
    const double l = filters[k].q * octave_rate / filters[k].frequency;
    filters[k].octave_length = l;
    filters[k].octave_first = static_cast<long long>(std::floor(-l / 2));
    filters[k].octave_count = static_cast<long long>(std::floor(l / 2)) - filters[k].octave_first;
  }
  // The Hann window's equivalent noise bandwidth, as librosa tabulates it.
  constexpr double kHannBandwidth = 1.50018310546875;
  double cutoff = 0.0;
  for (const CqtFilter& f : filters) {
    cutoff = std::max(cutoff, f.frequency * (1 + 0.5 * kHannBandwidth / f.q));
  }
  Require(cutoff <= sample_rate / 2, ErrorKind::kInvalidInput,
          "CQT top filter reaches " + std::to_string(cutoff) + " Hz, above the Nyquist frequency " +
              std::to_string(sample_rate / 2) + " Hz");
  return filters;
}

}  // namespace choreo::audio
