#include "core/audio/stft.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "core/util/random.h"

namespace choreo::audio {
namespace {

std::vector<float> Sine(double freq, double sr, std::size_t n, double amplitude = 1.0) {
  std::vector<float> y(n);
  for (std::size_t i = 0; i < n; ++i)
    y[i] = static_cast<float>(amplitude * std::sin(2 * M_PI * freq * i / sr));
  return y;
}

TEST(AudioStft, FrameCountIsCentred) {
  EXPECT_EQ(FrameCount(0, 512), 1);
  EXPECT_EQ(FrameCount(511, 512), 1);
  EXPECT_EQ(FrameCount(512, 512), 2);
  EXPECT_EQ(FrameCount(614400, 512), 1201);
}

TEST(AudioStft, MatchesADirectDftIncludingZeroPaddedEdges) {
  util::Random rng(7);
  std::vector<float> y(5000);
  for (float& v : y) v = static_cast<float>((rng.Bits() % 20001) / 10000.0 - 1.0);
  const Stft stft(StftSettings{256, 64, true});
  const int frames = FrameCount(y.size(), 64);
  std::vector<float> mags(static_cast<std::size_t>(frames) * stft.bins());
  stft.Magnitudes(y.data(), y.size(), 0, frames, mags.data());
  for (int t : {0, 1, 40, frames - 1}) {
    for (int k : {0, 1, 17, 128}) {
      std::complex<double> sum = 0;
      for (int n = 0; n < 256; ++n) {
        const long long j = static_cast<long long>(t) * 64 - 128 + n;
        const double x = (j >= 0 && j < static_cast<long long>(y.size())) ? y[j] : 0.0;
        const double w = 0.5 - 0.5 * std::cos(2 * M_PI * n / 256);
        sum += x * w * std::polar(1.0, -2 * M_PI * k * n / 256);
      }
      EXPECT_NEAR(mags[static_cast<std::size_t>(t) * stft.bins() + k], std::abs(sum),
                  1e-4 * (1 + std::abs(sum)))
          << "frame " << t << " bin " << k;
    }
  }
}

TEST(AudioStft, HannSinePeaksAtItsBinWithQuarterWindowGain) {
  const double sr = 30720;
  const std::vector<float> y = Sine(15.0 * 100, sr, 30720, 0.5);  // exactly bin 100 of 2048
  const Stft stft;
  std::vector<float> mags(stft.bins());
  stft.Magnitudes(y.data(), y.size(), 20, 1, mags.data());
  int best = 0;
  for (int k = 1; k < stft.bins(); ++k) {
    if (mags[k] > mags[best]) best = k;
  }
  EXPECT_EQ(best, 100);
  EXPECT_NEAR(mags[100], 0.5 * 2048 / 4, 0.5);  // A * N / 4 for a periodic Hann
  EXPECT_NEAR(mags[99], mags[101], 1e-2);
  EXPECT_LT(mags[103], 1e-2 * mags[100]);
}

TEST(AudioStft, RectangularWindowAndSettingsValidation) {
  const Stft rect(StftSettings{64, 32, false});
  std::vector<float> ones(64, 1.0f);
  std::vector<float> mags(rect.bins());
  rect.Magnitudes(ones.data(), ones.size(), 1, 1, mags.data());  // frame 1 covers samples 0..63
  EXPECT_FLOAT_EQ(mags[0], 64.0f);
  EXPECT_NEAR(mags[5], 0.0f, 1e-4);
  EXPECT_THROW(Stft(StftSettings{63, 32, true}), std::exception);
  EXPECT_THROW(Stft(StftSettings{64, 0, true}), std::exception);
}

}  // namespace
}  // namespace choreo::audio
