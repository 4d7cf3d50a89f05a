#include "core/audio/power_to_db.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/util/random.h"

namespace choreo::audio {
namespace {

TEST(AudioPowerToDb, TenLog10WithAminAndGlobalTopDb) {
  std::vector<float> x{1.0f, 100.0f, 1e-3f, 0.0f, 1e-12f, 1e5f};
  PowerToDb(x.data(), x.size());
  EXPECT_FLOAT_EQ(x[0], 0.0f);
  EXPECT_FLOAT_EQ(x[1], 20.0f);
  EXPECT_FLOAT_EQ(x[2], -30.0f);
  // max is 50 dB, so everything below -30 dB is clipped to -30.
  EXPECT_FLOAT_EQ(x[3], -30.0f);
  EXPECT_FLOAT_EQ(x[4], -30.0f);
  EXPECT_FLOAT_EQ(x[5], 50.0f);
}

TEST(AudioPowerToDb, SilenceIsMinus100AndTopDbCanBeDisabled) {
  std::vector<float> silent(10, 0.0f);
  PowerToDb(silent.data(), silent.size());
  for (float v : silent) EXPECT_NEAR(v, -100.0f, 1e-4);
  std::vector<float> x{1.0f, 1e-9f};
  PowerToDbSettings no_clip;
  no_clip.top_db = -1;
  PowerToDb(x.data(), x.size(), no_clip);
  EXPECT_FLOAT_EQ(x[1], -90.0f);
  std::vector<float> y{10.0f};
  PowerToDbSettings ref10;
  ref10.ref = 10.0f;
  PowerToDb(y.data(), y.size(), ref10);
  EXPECT_FLOAT_EQ(y[0], 0.0f);
}

TEST(AudioPowerToDb, Log10IsCorrectlyRoundedAndEdgesAreDefined) {
  // The vectorised log10 rounds to the float nearest the exact value, over the whole range.
  util::Random rng(3);
  std::vector<float> x(100000);
  for (float& v : x) v = static_cast<float>(std::pow(10.0, rng.Uniform(-10.0, 38.0)));
  std::vector<float> db = x;
  PowerToDbSettings no_clip;
  no_clip.top_db = -1;
  PowerToDb(db.data(), db.size(), no_clip);
  for (std::size_t i = 0; i < x.size(); ++i) {
    ASSERT_EQ(db[i], 10.0f * static_cast<float>(std::log10(static_cast<double>(x[i])))) << x[i];
  }
  // Below amin, NaN: amin (-100 dB); infinity: the float maximum's 385.3 dB.
  std::vector<float> edges{0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN(),
                           std::numeric_limits<float>::infinity()};
  PowerToDb(edges.data(), edges.size(), no_clip);
  EXPECT_NEAR(edges[0], -100.0f, 1e-4);
  EXPECT_NEAR(edges[1], -100.0f, 1e-4);
  EXPECT_NEAR(edges[2], -100.0f, 1e-4);
  EXPECT_NEAR(edges[3], 385.3f, 0.05);
}

}  // namespace
}  // namespace choreo::audio
