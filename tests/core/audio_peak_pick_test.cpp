#include "core/audio/peak_pick.h"

#include <gtest/gtest.h>

#include <limits>

#include "tests/support/audio_reference.h"
#include "tests/support/test_support.h"

namespace choreo::audio {
namespace {

TEST(AudioPeakPick, OnsetDefaultsPerFrameRate) {
  const PeakPickSettings s60 = PeakPickSettings::OnsetDefaults(30720, 512);
  EXPECT_EQ(s60.pre_max, 1);
  EXPECT_EQ(s60.post_max, 1);
  EXPECT_EQ(s60.pre_avg, 6);
  EXPECT_EQ(s60.post_avg, 7);
  EXPECT_EQ(s60.wait, 1);
  const PeakPickSettings s30 = PeakPickSettings::OnsetDefaults(15360, 512);
  EXPECT_EQ(s30.pre_max, 0);
  EXPECT_EQ(s30.post_max, 1);
  EXPECT_EQ(s30.pre_avg, 3);
  EXPECT_EQ(s30.post_avg, 4);
  EXPECT_EQ(s30.wait, 0);
}

TEST(AudioPeakPick, GreedyScanWithWaitAndMeanThreshold) {
  const PeakPickSettings s = PeakPickSettings::OnsetDefaults(30720, 512);
  //                     0  1    2    3  4  5    6    7  8  9 10   11
  std::vector<float> x{0, 0, 1.0f, 0.9f, 0, 0, 0.5f, 0.5f, 0, 0, 0, 0.05f};
  // 2: max of {1, 2} and above the mean + 0.07. 6: ties count (x[6] == max{x5, x6});
  // 7 is skipped by wait. 11: too small against its mean + delta? mean ~0.09, 0.05 < 0.16.
  EXPECT_EQ(PeakPick(x.data(), static_cast<int>(x.size()), s), (std::vector<std::int64_t>{2, 6}));
  // 30 fps: the max window is the frame itself and wait is 0, so a plateau gives a run.
  const PeakPickSettings s30 = PeakPickSettings::OnsetDefaults(15360, 512);
  std::vector<float> plateau{0, 0, 0, 1, 1, 0, 0, 0};
  EXPECT_EQ(PeakPick(plateau.data(), 8, s30), (std::vector<std::int64_t>{3, 4}));
}

TEST(AudioPeakPick, OnsetDetectNormalisesAndRejectsDegenerateEnvelopes) {
  const PeakPickSettings s = PeakPickSettings::OnsetDefaults(30720, 512);
  std::vector<float> scaled{0, 0, 100, 90, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(OnsetDetect(scaled.data(), 10, s), (std::vector<std::int64_t>{2}));
  std::vector<float> zeros(10, 0.0f);
  EXPECT_TRUE(OnsetDetect(zeros.data(), 10, s).empty());
  scaled[5] = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(OnsetDetect(scaled.data(), 10, s).empty());
  EXPECT_TRUE(OnsetDetect(scaled.data(), 0, s).empty());
}

TEST(AudioPeakPick, MatchesLibrosaExactlyFromItsEnvelope) {
  CHOREO_REQUIRE_SHARED();
  for (const std::string& path : testing::ReferencePaths()) {
    const testing::Reference& ref = testing::LoadReference(path);
    const auto peaks = OnsetDetect(ref.onset_env.data(), ref.frames,
                                   PeakPickSettings::OnsetDefaults(ref.sample_rate, 512));
    EXPECT_EQ(peaks, ref.onset_peaks) << ref.name;
  }
}

}  // namespace
}  // namespace choreo::audio
