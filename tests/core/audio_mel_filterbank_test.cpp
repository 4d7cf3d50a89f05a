#include "core/audio/mel_filterbank.h"

#include <gtest/gtest.h>

#include "core/audio/power_to_db.h"
#include "tests/support/audio_reference.h"
#include "tests/support/test_support.h"

namespace choreo::audio {
namespace {

TEST(AudioMelFilterbank, SlaneyFiltersHaveLibrosasSupport) {
  const MelFilterbank mel(30720, 2048);
  ASSERT_EQ(mel.mels(), 128);
  ASSERT_EQ(mel.bins(), 1025);
  // REFERENCE.md 2.2: filter 0 covers bins 1-3; bins 0 and 1024 have weight 0 everywhere.
  EXPECT_EQ(mel.Weight(0, 0), 0.0f);
  EXPECT_GT(mel.Weight(0, 1), 0.0f);
  EXPECT_GT(mel.Weight(0, 3), 0.0f);
  EXPECT_EQ(mel.Weight(0, 4), 0.0f);
  for (int i = 0; i < 128; ++i) {
    EXPECT_EQ(mel.Weight(i, 0), 0.0f);
    EXPECT_EQ(mel.Weight(i, 1024), 0.0f);
    int support = 0;
    double area = 0;
    for (int k = 0; k < 1025; ++k) {
      support += mel.Weight(i, k) > 0;
      area += mel.Weight(i, k) * 15.0;  // bin spacing 15 Hz
    }
    EXPECT_GE(support, 3) << i;
    EXPECT_LE(support, 58) << i;
    EXPECT_NEAR(area, 1.0, 0.35) << i;  // Slaney norm: unit area in Hz (up to sampling)
  }
  const MelFilterbank mel30(15360, 2048);
  EXPECT_GT(mel30.Weight(0, 6), 0.0f);
  EXPECT_EQ(mel30.Weight(0, 7), 0.0f);
}

TEST(AudioMelFilterbank, BlockProductSumsEachFrame) {
  const MelFilterbank mel(30720, 2048);
  const int block = 3;
  std::vector<float> power(1025 * block, 0.0f);
  for (int k = 0; k < 1025; ++k) power[k * block + 1] = 1.0f;  // frame 1: flat spectrum
  std::vector<float> out(128 * block);
  mel.Apply(power.data(), block, out.data());
  for (int i = 0; i < 128; ++i) {
    EXPECT_EQ(out[i * block + 0], 0.0f);
    float expected = 0;
    for (int k = 0; k < 1025; ++k) expected += mel.Weight(i, k);
    EXPECT_FLOAT_EQ(out[i * block + 1], expected);
  }
}

TEST(AudioMelFilterbank, MelspecDbMatchesLibrosaOnEveryReference) {
  CHOREO_REQUIRE_SHARED();
  const auto paths = testing::ReferencePaths();
  ASSERT_FALSE(paths.empty());
  for (const std::string& path : paths) {
    const testing::Reference& ref = testing::LoadReference(path);
    std::vector<float> db =
        MelPowerSpectrogram(ref.audio.data(), ref.audio.size(), ref.sample_rate);
    ASSERT_EQ(db.size(), ref.melspec_db.size()) << ref.name;
    PowerToDb(db.data(), db.size());
    // Wanted: <= 0.01 dB over the bins above (max - 60 dB). Measured: <= 1.2e-4.
    EXPECT_LE(testing::MaxAbsDiffAbove(ref.melspec_db, db, 60.0), 0.01) << ref.name;
    EXPECT_LE(testing::MaxAbsDiff(ref.melspec_db, db), 0.01) << ref.name;
  }
}

}  // namespace
}  // namespace choreo::audio
