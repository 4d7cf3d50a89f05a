#include "core/audio/cqt_full_rate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "core/audio/analysis.h"
#include "core/audio/chroma_cens.h"
#include "core/audio/cqt.h"
#include "core/util/random.h"
#include "tests/support/audio_reference.h"
#include "tests/support/test_support.h"

namespace choreo::audio {
namespace {

using testing::Sine;

// A few partials with a slow vibrato and some noise: a signal every row responds to.
std::vector<float> Music(double sr, double seconds, unsigned seed) {
  util::Random rng(seed);
  std::vector<float> y(static_cast<std::size_t>(sr * seconds));
  const double partials[] = {55.0, 130.8, 261.6, 392.0, 659.3, 1318.5, 2637.0};
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double t = i / sr;
    double v = 0.0;
    for (int p = 0; p < 7; ++p) {
      const double f = partials[p] * (1.0 + 0.003 * std::sin(2 * M_PI * (0.3 + 0.1 * p) * t));
      v += 0.1 * std::sin(2 * M_PI * f * t + p);
    }
    y[i] = static_cast<float>(v) + static_cast<float>(0.02 * rng.Normal());
  }
  return y;
}

double RelativeL2(const std::vector<float>& a, const std::vector<float>& b) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
    den += double(b[i]) * b[i];
  }
  return std::sqrt(num / den);
}

TEST(AudioCqtFullRate, SineLightsItsOwnBinInEveryOctaveAtBothRates) {
  for (double sr : {30720.0, 15360.0}) {
    const FullRateCqt cqt(sr, 0.0);
    ASSERT_EQ(cqt.bins(), 252);
    for (int bin : {10, 60, 100, 150, 200, 245}) {
      const double freq = kC1Hz * std::pow(2.0, bin / 36.0);
      const std::vector<float> y = Sine(freq, sr, 3.0);
      const int frames = cqt.Frames(y.size());
      ASSERT_EQ(frames, 1 + static_cast<int>(y.size() / 512));
      const std::vector<float> c = cqt.Magnitudes(y.data(), y.size());
      ASSERT_EQ(c.size(), static_cast<std::size_t>(252) * frames);
      const int t = frames / 2;
      EXPECT_EQ(testing::LoudestRow(c, 252, frames, t), bin) << freq << " Hz at " << sr;
      const int far = bin > 126 ? bin - 72 : bin + 72;
      EXPECT_LT(c[std::size_t(far) * frames + t], 1e-3 * c[std::size_t(bin) * frames + t]);
    }
  }
}

TEST(AudioCqtFullRate, AgreesWithLibrosasOctaveAlgorithm) {
  // Same filters, lengths and scale as ConstantQ: the magnitudes differ only by librosa's
  // basis sparsification and its soxr halving.
  for (double sr : {30720.0, 15360.0}) {
    for (double tuning : {0.0, -0.31, 0.17}) {
      const std::vector<float> y = Music(sr, 6.0, 7);
      const std::vector<float> fast = FullRateCqt(sr, tuning).Magnitudes(y.data(), y.size());
      const std::vector<float> exact = ConstantQ(sr, tuning).Magnitudes(y.data(), y.size());
      ASSERT_EQ(fast.size(), exact.size());
      EXPECT_LT(RelativeL2(fast, exact), 0.01) << sr << " Hz, tuning " << tuning;
    }
  }
  // On a sine at a row's centre both give the same peak magnitude.
  const double sr = 30720;
  for (int bin : {20, 90, 170, 240}) {
    const std::vector<float> y = Sine(kC1Hz * std::pow(2.0, bin / 36.0), sr, 4.0);
    const std::vector<float> fast = FullRateCqt(sr, 0.0).Magnitudes(y.data(), y.size());
    const std::vector<float> exact = ConstantQ(sr, 0.0).Magnitudes(y.data(), y.size());
    const int frames = FullRateCqt(sr, 0.0).Frames(y.size());
    const std::size_t cell = std::size_t(bin) * frames + frames / 2;
    EXPECT_NEAR(fast[cell] / exact[cell], 1.0, 2e-3) << bin;
  }
}

TEST(AudioCqtFullRate, BlocksJoinSeamlesslyOnLongInput) {
  // 100 s at 60 fps is 6001 frames: several FFT blocks. A steady sine's magnitude must not
  // move at the block joins, and the frames of a 20 s prefix must match the long run's.
  const double sr = 30720;
  const FullRateCqt cqt(sr, 0.0);
  const int bin = 130;
  const std::vector<float> y = Sine(kC1Hz * std::pow(2.0, bin / 36.0), sr, 100.0);
  int blocks = 0;
  std::vector<float> row(cqt.Frames(y.size()));
  cqt.Magnitudes(y.data(), y.size(), [&](int t0, int n, const float* data) {
    ++blocks;
    std::copy(data + std::size_t(bin) * n, data + std::size_t(bin + 1) * n, row.begin() + t0);
  });
  EXPECT_GE(blocks, 3);
  float lo = row[200], hi = row[200];
  for (std::size_t t = 200; t + 200 < row.size(); ++t) {
    lo = std::min(lo, row[t]);
    hi = std::max(hi, row[t]);
  }
  EXPECT_LT((hi - lo) / hi, 1e-4);

  const std::vector<float> music = Music(sr, 100.0, 3);
  const std::vector<float> whole = cqt.Magnitudes(music.data(), music.size());
  const std::size_t prefix_n = static_cast<std::size_t>(20 * sr);
  const std::vector<float> prefix = cqt.Magnitudes(music.data(), prefix_n);
  const int frames = cqt.Frames(music.size());
  const int prefix_frames = cqt.Frames(prefix_n);
  // Against each frame's strongest row (chroma normalises every frame).
  double worst = 0.0;
  for (int t = 0; t < prefix_frames - 200; ++t) {  // the filters and their ringing stay inside
    float top = 0.0f;
    for (int k = 0; k < 252; ++k) top = std::max(top, prefix[std::size_t(k) * prefix_frames + t]);
    for (int k = 0; k < 252; ++k) {
      const float a = whole[std::size_t(k) * frames + t];
      const float b = prefix[std::size_t(k) * prefix_frames + t];
      worst = std::max(worst, std::abs(double(a) - b) / top);
    }
  }
  EXPECT_LT(worst, 1e-4);
}

TEST(AudioCqtFullRate, RepeatableAndThreadSafe) {
  const double sr = 30720;
  const std::vector<float> y = Music(sr, 5.0, 11);
  const FullRateCqt cqt(sr, 0.05);
  const std::vector<float> first = cqt.Magnitudes(y.data(), y.size());
  std::vector<float> a, b;
  std::thread ta([&] { a = cqt.Magnitudes(y.data(), y.size()); });
  std::thread tb([&] { b = FullRateCqt(sr, 0.05).Magnitudes(y.data(), y.size()); });
  ta.join();
  tb.join();
  EXPECT_EQ(a, first);
  EXPECT_EQ(b, first);
}

TEST(AudioCqtFullRate, ShortSilentAndInvalidInput) {
  const FullRateCqt cqt(30720, 0.0);
  const std::vector<float> one{0.25f};
  const std::vector<float> c = cqt.Magnitudes(one.data(), one.size());
  ASSERT_EQ(c.size(), 252u);  // one frame
  for (float v : c) EXPECT_TRUE(std::isfinite(v));
  const std::vector<float> silence(30720, 0.0f);
  for (float v : cqt.Magnitudes(silence.data(), silence.size())) EXPECT_EQ(v, 0.0f);
  EXPECT_NEAR(cqt.tuned_fmin(), kC1Hz, 1e-12);
  EXPECT_THROW(FullRateCqt(7680, 0.0), std::exception);  // top filters above Nyquist
  CqtSettings bad;
  bad.band_halfwidth = 0.0;
  EXPECT_THROW(FullRateCqt(30720, 0.0, bad), std::exception);
}

TEST(AudioCqtFullRate, ChromaCensMatchesLibrosaOnEveryReference) {
  CHOREO_REQUIRE_SHARED();
  for (const std::string& path : testing::ReferencePaths()) {
    const testing::Reference& ref = testing::LoadReference(path);
    // FullRateCqt block by block through Analyze's CQT stage.
    std::vector<float> chroma = CqtChroma(ref.audio.data(), ref.audio.size(), ref.sample_rate,
                                          ref.tuning, CqtAlgorithm::kFullRate);
    ASSERT_EQ(chroma.size(), ref.chroma_cens.size()) << ref.name;
    ChromaToCens(chroma.data(), ref.frames);
    const testing::CosineStats cos = testing::ColumnCosine(ref.chroma_cens, chroma, 12, ref.frames);
    // Wanted: a mean of 0.99 and 0.97 on every file; measured >= 0.99993 per file and
    // 0.9995 at the worst frame.
    EXPECT_GE(cos.mean, 0.9995) << ref.name;
    EXPECT_GE(cos.min, 0.99) << ref.name;
    // REFERENCE.md 4's per-cell bound (measured 0.023); its 99%-within-1e-3 needs librosa's own
    // algorithm (63-99% of cells here).
    EXPECT_LE(testing::MaxAbsDiff(ref.chroma_cens, chroma), 0.03) << ref.name;
  }
}

}  // namespace
}  // namespace choreo::audio
