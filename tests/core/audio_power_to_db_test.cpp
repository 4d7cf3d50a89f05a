#include "core/audio/power_to_db.h"

#include <gtest/gtest.h>

#include <vector>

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

}  // namespace
}  // namespace choreo::audio
