#include "core/audio/onset_strength.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "tests/support/audio_reference.h"
#include "tests/support/test_support.h"

namespace choreo::audio {
namespace {

TEST(AudioOnsetStrength, PositiveDifferencesShiftedByThreeFrames) {
  // 2 bands, 8 frames. env[t] = mean_b max(0, S[b, t-2] - S[b, t-3]) for t >= 3.
  const std::vector<float> s{0, 0, 4, 4, 1, 1, 5, 5,  //
                             0, 2, 2, 0, 0, 0, 0, 9};
  const std::vector<float> env = OnsetStrength(s.data(), 2, 8);
  ASSERT_EQ(env.size(), 8u);
  EXPECT_EQ(env[0], 0.0f);
  EXPECT_EQ(env[1], 0.0f);
  EXPECT_EQ(env[2], 0.0f);
  EXPECT_FLOAT_EQ(env[3], (0 + 2) / 2.0f);  // S[:,1] - S[:,0]
  EXPECT_FLOAT_EQ(env[4], (4 + 0) / 2.0f);
  EXPECT_FLOAT_EQ(env[5], (0 + 0) / 2.0f);
  EXPECT_FLOAT_EQ(env[6], (0 + 0) / 2.0f);
  EXPECT_FLOAT_EQ(env[7], (0 + 0) / 2.0f);  // the last two frames never count
  OnsetStrengthSettings median;
  median.aggregate = OnsetAggregate::kMedian;
  const std::vector<float> med = OnsetStrength(s.data(), 2, 8, median);
  EXPECT_FLOAT_EQ(med[4], 2.0f);
  EXPECT_EQ(OnsetStrength(s.data(), 2, 2).size(), 2u);
}

TEST(AudioOnsetStrength, MatchesLibrosaFromItsMelspec) {
  CHOREO_REQUIRE_SHARED();
  for (const std::string& path : testing::ReferencePaths()) {
    const testing::Reference& ref = testing::LoadReference(path);
    const std::vector<float> env = OnsetStrength(ref.melspec_db.data(), 128, ref.frames);
    const float top = *std::max_element(ref.onset_env.begin(), ref.onset_env.end());
    // The float32 running band sum reproduces librosa's rounding.
    EXPECT_LE(testing::MaxAbsDiff(ref.onset_env, env), 1e-6 * top) << ref.name;
  }
}

}  // namespace
}  // namespace choreo::audio
