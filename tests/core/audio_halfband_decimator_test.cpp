#include "core/audio/halfband_decimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "core/util/random.h"

namespace choreo::audio {
namespace {

double Response(const std::vector<double>& taps, double f) {
  std::complex<double> sum = 0.0;
  for (int k = -kHalfbandHalfLength; k <= kHalfbandHalfLength; ++k)
    sum += taps[k + kHalfbandHalfLength] * std::polar(1.0, -2 * M_PI * f * k);
  return std::abs(sum);
}

TEST(AudioHalfbandDecimator, TapsAreAHalfbandLowpass) {
  const std::vector<double>& taps = HalfbandTaps();
  ASSERT_EQ(taps.size(), std::size_t(2 * kHalfbandHalfLength + 1));
  double sum = 0.0;
  for (int k = -kHalfbandHalfLength; k <= kHalfbandHalfLength; ++k) {
    const double h = taps[k + kHalfbandHalfLength];
    sum += h;
    EXPECT_EQ(h, taps[-k + kHalfbandHalfLength]);  // linear phase
    if (k != 0 && k % 2 == 0) {
      EXPECT_EQ(h, 0.0) << k;
    }
  }
  EXPECT_NEAR(sum, 1.0, 1e-15);
  EXPECT_NEAR(taps[kHalfbandHalfLength], 0.5, 1e-6);
  for (double f = 0.0; f <= kHalfbandPassband; f += 0.001)
    EXPECT_NEAR(Response(taps, f), 1.0, 2e-6) << f;
  for (double f = kHalfbandStopband; f <= 0.5; f += 0.001) EXPECT_LT(Response(taps, f), 1e-6) << f;
}

TEST(AudioHalfbandDecimator, DecimateIsTheFilterAtEvenSamplesWithZeroOutside) {
  util::Random rng(5);
  const std::vector<double>& taps = HalfbandTaps();
  for (long long n : {1LL, 47LL, 1000LL, 1001LL}) {
    std::vector<float> x(static_cast<std::size_t>(n));
    for (float& v : x) v = static_cast<float>(rng.Uniform(-1.0, 1.0));
    for (long long start : {-60LL, -2LL, 0LL, 10LL, n - n % 2 + 4}) {
      const long long count = n / 2 + 40;
      std::vector<float> out(static_cast<std::size_t>(count));
      std::vector<float> scratch;
      HalfbandDecimate(x.data(), n, start, count, out.data(), &scratch);
      for (long long m = 0; m < count; ++m) {
        double expected = 0.0;
        for (int k = -kHalfbandHalfLength; k <= kHalfbandHalfLength; ++k) {
          const long long i = start + 2 * m - k;
          if (i >= 0 && i < n) expected += taps[k + kHalfbandHalfLength] * x[i];
        }
        EXPECT_NEAR(out[m], expected, 1e-6) << "n " << n << " start " << start << " m " << m;
      }
    }
  }
  std::vector<float> out(4);
  std::vector<float> scratch;
  const float x = 1.0f;
  EXPECT_THROW(HalfbandDecimate(&x, 1, 1, 4, out.data(), &scratch), std::exception);
}

}  // namespace
}  // namespace choreo::audio
