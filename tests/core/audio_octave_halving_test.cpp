#include "core/audio/octave_halving.h"

#include <gtest/gtest.h>

#include <cmath>

namespace choreo::audio {
namespace {

double Rms(const std::vector<float>& y, std::size_t from, std::size_t to) {
  double s = 0;
  for (std::size_t i = from; i < to; ++i) s += double(y[i]) * y[i];
  return std::sqrt(s / (to - from));
}

TEST(AudioOctaveHalving, LengthIsHalfRoundedUp) {
  for (std::size_t n : {0u, 1u, 2u, 3u, 1001u, 96001u}) {
    std::vector<float> y(n, 0.25f);
    EXPECT_EQ(HalveSampleRate(y.data(), y.size()).size(), (n + 1) / 2) << n;
  }
}

TEST(AudioOctaveHalving, PassbandScaledBySqrt2StopbandRemoved) {
  const std::size_t n = 40000;
  std::vector<float> low(n), high(n);
  for (std::size_t i = 0; i < n; ++i) {
    low[i] = static_cast<float>(std::sin(2 * M_PI * 0.1 * i));   // 0.2 of the output Nyquist
    high[i] = static_cast<float>(std::sin(2 * M_PI * 0.3 * i));  // above the output Nyquist
  }
  const std::vector<float> l = HalveSampleRate(low.data(), n);
  const std::vector<float> h = HalveSampleRate(high.data(), n);
  // Away from the edges: a sine of amplitude sqrt(2) (scale=True), in phase with input 2m.
  EXPECT_NEAR(Rms(l, 2000, 18000), 1.0, 1e-3);
  for (std::size_t m = 5000; m < 5010; ++m) EXPECT_NEAR(l[m], std::sqrt(2.0) * low[2 * m], 2e-3);
  EXPECT_LT(Rms(h, 2000, 18000), 1e-5);  // >= 100 dB down
}

}  // namespace
}  // namespace choreo::audio
