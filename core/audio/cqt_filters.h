// The constant-Q filter set of librosa.cqt (0.10.2, REFERENCE.md section 2.10): each row's centre
// frequency, Q and length, and the pass of librosa's octave loop that computes it. Shared by the
// two CQT algorithms: ConstantQ (cqt.h, librosa's own) and FullRateCqt (cqt_full_rate.h).
#pragma once

#include <vector>

namespace choreo::audio {

inline constexpr double kC1Hz = 32.70319566257483;  // 440 * 2^(-45/12)

struct CqtSettings {
  double fmin = kC1Hz;        // lowest bin before tuning, Hz
  int n_bins = 252;           // >= 2; filters above the Nyquist frequency are rejected
  int bins_per_octave = 36;   // >= 1
  double filter_scale = 1.0;  // > 0
  double sparsity = 0.01;     // [0, 1): ConstantQ drops this fraction of each filter's L1 mass
  // (0, 64]: FullRateCqt keeps each filter's spectrum within this many Hann bins of its centre
  // (the main lobe is +-2; +-4 holds all but 0.6% of the L1 mass, close to librosa's sparsity).
  double band_halfwidth = 4.0;
  int hop = 512;  // >= 1; ConstantQ needs it divisible by 2^(octaves - 1)
};

struct CqtFilter {
  double frequency = 0;  // Hz, tuned: fmin * 2^(tuning / bpo) * 2^(k / bpo)
  double q = 0;          // quality factor: frequency / bandwidth
  double length = 0;     // L_k = q * sample_rate / frequency, samples at the original rate
  int octave = 0;        // 0 = the top octave: librosa computes row k at sample_rate / 2^octave
  // The time-domain filter librosa builds at its octave's rate: length l = q * rate / frequency,
  // a periodic Hann of `octave_count` samples at positions octave_first .. octave_first +
  // octave_count - 1 (floor(-l/2) .. floor(l/2) - 1).
  double octave_length = 0;
  long long octave_first = 0;
  long long octave_count = 0;
};

// settings.fmin shifted by `tuning` (fractions of a bin, librosa's estimate_tuning):
// fmin * 2^(tuning / bins_per_octave). Error(kInvalidInput) for bad settings or tuning.
double TunedFmin(const CqtSettings& settings, double tuning);

// Rows 0 .. n_bins - 1, lowest first. `tuned_fmin` is settings.fmin shifted by the tuning.
// Errors: Error(kInvalidInput) for settings out of range or a top filter above Nyquist.
std::vector<CqtFilter> CqtFilterSet(double sample_rate, double tuned_fmin,
                                    const CqtSettings& settings);

int CqtOctaveCount(const CqtSettings& settings);

}  // namespace choreo::audio
