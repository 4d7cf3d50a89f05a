#include "core/audio/halfband_decimator.h"
#include "core/util/simd.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace choreo::audio {
namespace {

// I0, the modified Bessel function of order 0, by its power series (converges for any x).
double BesselI0(double x) {
  double sum = 1.0;
  double term = 1.0;
  for (int k = 1; k < 200; ++k) {
    term *= (x / (2.0 * k)) * (x / (2.0 * k));
    sum += term;
    if (term < 1e-17 * sum) break;
  }
  return sum;
}

std::vector<double> DesignTaps() {
  // Kaiser beta for 120 dB (Kaiser's formula 0.1102 (A - 8.7)); cutoff at a quarter of the rate.
  constexpr double kBeta = 0.1102 * (120.0 - 8.7);
  const int half = kHalfbandHalfLength;
  std::vector<double> taps(2 * half + 1);
  const double norm = BesselI0(kBeta);
  for (int k = -half; k <= half; ++k) {
    const double r = static_cast<double>(k) / (half + 1);
    const double window = BesselI0(kBeta * std::sqrt(std::max(0.0, 1.0 - r * r))) / norm;
    const double sinc = k == 0 ? 0.5 : std::sin(M_PI * k / 2.0) / (M_PI * k);
    taps[k + half] = (k != 0 && k % 2 == 0) ? 0.0 : sinc * window;
  }
  // Unit gain at DC.
  double sum = 0.0;
  for (double t : taps) sum += t;
  for (double& t : taps) t /= sum;
  return taps;
}

// out[m] = h0 even[m] + sum_j h_j (odd[m - j - 1] + odd[m + j]), with odd[] offset by `half`.
// In chunks of 64 outputs, so the accumulators stay in L1 while the taps run.
CHOREO_SIMD_CLONES_WIDE
void HalfbandKernel(const float* even, const float* odd, const float* odd_taps, float centre,
                    long long count, float* out) {
  constexpr int kChunk = 64;
  constexpr int kTaps = kHalfbandHalfLength / 2 + 1;
  for (long long m0 = 0; m0 < count; m0 += kChunk) {
    const int n = static_cast<int>(std::min<long long>(kChunk, count - m0));
    float acc[kChunk];
    for (int i = 0; i < n; ++i) acc[i] = centre * even[m0 + i];
    for (int j = 0; j < kTaps; ++j) {
      const float h = odd_taps[j];
      const float* before = odd + m0 - j - 1;
      const float* after = odd + m0 + j;
      for (int i = 0; i < n; ++i) acc[i] += h * (before[i] + after[i]);
    }
    for (int i = 0; i < n; ++i) out[m0 + i] = acc[i];
  }
}

// dst[i] = x[first + 2i] for i = 0 .. count - 1, zero where first + 2i is outside 0 .. n - 1.
CHOREO_SIMD_CLONES
void StrideTwoCopy(const float* x, long long n, long long first, long long count, float* dst) {
  // Indices below 0: i < ceil(-first / 2); at or past n: i >= ceil((n - first) / 2).
  const long long lo = std::clamp<long long>((-first + 1) / 2, 0, count);
  const long long hi = std::clamp<long long>((n - first + 1) / 2, lo, count);
  for (long long i = 0; i < lo; ++i) dst[i] = 0.0f;
  const float* src = x + first;
  for (long long i = lo; i < hi; ++i) dst[i] = src[2 * i];
  for (long long i = hi; i < count; ++i) dst[i] = 0.0f;
}

}  // namespace

const std::vector<double>& HalfbandTaps() {
  static const std::vector<double> taps = DesignTaps();
  return taps;
}

void HalfbandDecimate(const float* x, long long n, long long start, long long count, float* out,
                      std::vector<float>* scratch) {
  Require(start % 2 == 0 && count >= 0, ErrorKind::kInternal, "halfband start must be even");
  const std::vector<double>& taps = HalfbandTaps();
  const int half = kHalfbandHalfLength;
  const int reach = half / 2 + 1;  // odd samples needed either side, in odd-sample units
  float odd_taps[kHalfbandHalfLength / 2 + 1];
  for (int j = 0; j < reach; ++j) odd_taps[j] = static_cast<float>(taps[half + 2 * j + 1]);
  // Segment by segment, so the split copies stay in cache (and a process does not fault in
  // megabytes of fresh scratch for one block): each output reads the same inputs either way.
  // even[m] = x[s + 2m], odd[i] = x[s + 2(i - reach) + 1], zero outside the signal.
  constexpr long long kSegment = 8192;
  const long long longest = std::min(count, kSegment);
  scratch->resize(static_cast<std::size_t>(2 * longest + 2 * reach));
  float* even = scratch->data();
  float* odd = even + longest;
  for (long long m0 = 0; m0 < count; m0 += kSegment) {
    const long long segment = std::min(kSegment, count - m0);
    const long long s = start + 2 * m0;
    StrideTwoCopy(x, n, s, segment, even);
    StrideTwoCopy(x, n, s - 2 * reach + 1, segment + 2 * reach, odd);
    HalfbandKernel(even, odd + reach, odd_taps, static_cast<float>(taps[half]), segment, out + m0);
  }
}

}  // namespace choreo::audio
