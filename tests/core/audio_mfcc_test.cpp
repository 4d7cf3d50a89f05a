#include "core/audio/mfcc.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/audio_reference.h"
#include "tests/support/test_support.h"

namespace choreo::audio {
namespace {

TEST(AudioMfcc, OrthonormalDctOfConstantAndCosine) {
  const Mfcc mfcc(128);
  std::vector<float> mel(128 * 2);
  for (int n = 0; n < 128; ++n) {
    mel[n * 2 + 0] = -100.0f;                                                     // silence
    mel[n * 2 + 1] = static_cast<float>(std::cos(M_PI * 3 * (2 * n + 1) / 256));  // basis 3
  }
  std::vector<float> out(20 * 2);
  mfcc.Apply(mel.data(), 2, 2, out.data(), 2);
  EXPECT_NEAR(out[0], -100.0 * std::sqrt(128.0), 1e-3);  // -1131.371
  for (int q = 1; q < 20; ++q) EXPECT_NEAR(out[q * 2], 0.0, 1e-3) << q;
  for (int q = 0; q < 20; ++q) {
    EXPECT_NEAR(out[q * 2 + 1], q == 3 ? std::sqrt(64.0) : 0.0, 1e-5) << q;  // sqrt(2/128)*64
  }
  EXPECT_THROW(Mfcc(128, MfccSettings{0}), std::exception);
  EXPECT_THROW(Mfcc(128, MfccSettings{129}), std::exception);
}

TEST(AudioMfcc, MatchesLibrosaFromItsMelspec) {
  CHOREO_REQUIRE_SHARED();
  const Mfcc mfcc(128);
  for (const std::string& path : testing::ReferencePaths()) {
    const testing::Reference& ref = testing::LoadReference(path);
    std::vector<float> out(static_cast<std::size_t>(20) * ref.frames);
    mfcc.Apply(ref.melspec_db.data(), ref.frames, ref.frames, out.data(), ref.frames);
    // librosa's DCT runs in float32 (scipy.fftpack); a double DCT agrees to ~1e-4.
    EXPECT_LE(testing::MaxAbsDiff(ref.mfcc, out), 2e-4) << ref.name;
  }
}

}  // namespace
}  // namespace choreo::audio
