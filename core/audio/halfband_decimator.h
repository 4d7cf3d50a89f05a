// Decimation by 2 with a linear-phase halfband FIR (Kaiser-windowed sinc, 47 taps, 25 of them
// non-zero): flat to 1.5e-6 below 0.15 of the input rate and 120 dB down above 0.35, so
// everything below 0.15 * rate survives and nothing folds onto it. Output m is the filtered
// input at 2m (zero delay); the input is zero outside 0 .. n - 1.
// FullRateCqt uses it to halve the FFT of a block when every filter lies below 0.15 of the rate.
#pragma once

#include <vector>

namespace choreo::audio {

inline constexpr int kHalfbandHalfLength = 23;     // taps at offsets -23 .. 23
inline constexpr double kHalfbandPassband = 0.15;  // of the input rate
inline constexpr double kHalfbandStopband = 0.35;  // of the input rate

// h[-23 .. 23] as taps[0 .. 46]; h[0] = 1/2 and h at the other even offsets is 0.
const std::vector<double>& HalfbandTaps();

// out[m] = sum_k h[k] x[start + 2m - k] for m = 0 .. count - 1. `start` must be even and may lie
// outside the signal. `scratch` grows as needed; reuse it across calls.
void HalfbandDecimate(const float* x, long long n, long long start, long long count, float* out,
                      std::vector<float>* scratch);

}  // namespace choreo::audio
