#include "core/audio/chroma_cens.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/audio/cqt.h"
#include "tests/support/audio_reference.h"
#include "tests/support/test_support.h"

namespace choreo::audio {
namespace {

TEST(AudioChromaCens, FoldsThreeBinsPerPitchClassAndNormalises) {
  const int frames = 60;
  std::vector<float> cqt(36 * frames, 0.0f);
  // Rows 35, 0, 1 are C; rows 2, 3, 4 are C#.
  for (int t = 0; t < frames; ++t) {
    cqt[35 * frames + t] = 1.0f;
    cqt[0 * frames + t] = 1.0f;
    cqt[3 * frames + t] = 2.0f;
  }
  std::vector<float> chroma(12 * frames, 0.0f);
  AccumulateChroma(cqt.data(), 0, 36, frames, ChromaCensSettings{}, chroma.data());
  EXPECT_FLOAT_EQ(chroma[0 * frames + 5], 2.0f);
  EXPECT_FLOAT_EQ(chroma[1 * frames + 5], 2.0f);
  EXPECT_FLOAT_EQ(chroma[2 * frames + 5], 0.0f);
  ChromaToCens(chroma.data(), frames);
  // L1 -> 0.5 each, quantised to 1.0, smoothed, L2-normalised: 1/sqrt(2) in the middle.
  EXPECT_NEAR(chroma[0 * frames + 30], 1 / std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(chroma[1 * frames + 30], 1 / std::sqrt(2.0), 1e-6);
  EXPECT_EQ(chroma[5 * frames + 30], 0.0f);
  // Silence stays zero.
  std::vector<float> zeros(12 * frames, 0.0f);
  ChromaToCens(zeros.data(), frames);
  for (float v : zeros) EXPECT_EQ(v, 0.0f);
}

TEST(AudioChromaCens, MatchesLibrosaWithItsTuning) {
  CHOREO_REQUIRE_SHARED();
  for (const std::string& path : testing::ReferencePaths()) {
    const testing::Reference& ref = testing::LoadReference(path);
    const ConstantQ cqt(ref.sample_rate, ref.tuning);
    std::vector<float> chroma(static_cast<std::size_t>(12) * ref.frames, 0.0f);
    cqt.Magnitudes(ref.audio.data(), ref.audio.size(),
                   [&](int first, int rows, int frames, const float* data) {
                     AccumulateChroma(data, first, rows, frames, ChromaCensSettings{},
                                      chroma.data());
                   });
    ChromaToCens(chroma.data(), ref.frames);
    const testing::CosineStats cos = testing::ColumnCosine(ref.chroma_cens, chroma, 12, ref.frames);
    EXPECT_GE(cos.mean, 0.99) << ref.name;
    EXPECT_GE(cos.min, 0.97) << ref.name;
    // REFERENCE.md 4's suggested cell test.
    EXPECT_LE(testing::MaxAbsDiff(ref.chroma_cens, chroma), 0.03) << ref.name;
    std::size_t close = 0;
    for (std::size_t i = 0; i < chroma.size(); ++i)
      close += std::abs(chroma[i] - ref.chroma_cens[i]) <= 1e-3;
    EXPECT_GE(close, chroma.size() * 99 / 100) << ref.name;
  }
}

}  // namespace
}  // namespace choreo::audio
