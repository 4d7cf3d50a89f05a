#include "core/audio/cqt.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/audio_reference.h"

namespace choreo::audio {
namespace {

TEST(AudioCqt, SineLightsItsOwnBinInEveryOctave) {
  const double sr = 30720;
  const ConstantQ cqt(sr, 0.0);
  ASSERT_EQ(cqt.octaves(), 7);
  ASSERT_EQ(cqt.bins(), 252);
  for (int bin : {10, 60, 100, 150, 200, 245}) {
    const double freq = kC1Hz * std::pow(2.0, bin / 36.0);
    const std::vector<float> y = testing::Sine(freq, sr, 3.0);
    const int frames = cqt.Frames(y.size());
    ASSERT_EQ(frames, 1 + static_cast<int>(y.size() / 512));
    const std::vector<float> c = cqt.Magnitudes(y.data(), y.size());
    ASSERT_EQ(c.size(), static_cast<std::size_t>(252) * frames);
    const int t = frames / 2;
    EXPECT_EQ(testing::LoudestRow(c, 252, frames, t), bin) << freq << " Hz";
    // Far bins are quiet (sparse basis, band-limited filters).
    const int far = bin > 126 ? bin - 72 : bin + 72;
    EXPECT_LT(c[static_cast<std::size_t>(far) * frames + t],
              0.01 * c[static_cast<std::size_t>(bin) * frames + t]);
  }
}

TEST(AudioCqt, TuningShiftsTheFilters) {
  const double sr = 30720;
  EXPECT_NEAR(ConstantQ(sr, 0.0).tuned_fmin(), kC1Hz, 1e-12);
  EXPECT_NEAR(ConstantQ(sr, 0.5).tuned_fmin(), kC1Hz * std::pow(2.0, 0.5 / 36), 1e-12);
  // 7 octaves of 36 bins reach 4165 Hz: too high for 7680 Hz audio.
  EXPECT_THROW(ConstantQ(7680, 0.0), std::exception);
  CqtSettings odd;
  odd.hop = 100;  // not divisible by 2^6
  EXPECT_THROW(ConstantQ(sr, 0.0, odd), std::exception);
}

}  // namespace
}  // namespace choreo::audio
