// Seeded randomness with our own distributions: reproducible, in range, roughly right.
#include "core/synth/random.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace choreo::synth {
namespace {

TEST(SynthRandom, SameSeedSameStream) {
  Random a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.Uniform();
    EXPECT_EQ(x, b.Uniform());
    differs |= x != c.Uniform();
  }
  EXPECT_TRUE(differs);
  // The first draw is pinned: std::mt19937_64 is standardised, our conversion is ours.
  Random d(5489);  // the default seed of std::mt19937_64
  EXPECT_EQ(d.Bits(), 14514284786278117030ull);
  EXPECT_NE(MixSeed(1, 2), MixSeed(2, 1));
  EXPECT_EQ(MixSeed(5, 6), MixSeed(5, 6));
}

TEST(SynthRandom, DistributionsStayInRangeWithTheRightMoments) {
  Random r(7);
  const int n = 20000;
  double sum = 0, sum2 = 0;
  int counts[5] = {0, 0, 0, 0, 0};
  int chosen[3] = {0, 0, 0};
  for (int i = 0; i < n; ++i) {
    const double u = r.Uniform(2.0, 3.0);
    ASSERT_GE(u, 2.0);
    ASSERT_LT(u, 3.0);
    const int k = r.Below(5);
    ASSERT_GE(k, 0);
    ASSERT_LT(k, 5);
    ++counts[k];
    const double z = r.Normal();
    sum += z, sum2 += z * z;
    ++chosen[r.Weighted({1.0, 0.0, 3.0})];
  }
  for (int c : counts) EXPECT_NEAR(c, n / 5, 300);
  EXPECT_NEAR(sum / n, 0.0, 0.03);
  EXPECT_NEAR(sum2 / n, 1.0, 0.04);
  EXPECT_EQ(chosen[1], 0);
  EXPECT_NEAR(chosen[2] / double(n), 0.75, 0.02);
  EXPECT_THROW(r.Below(0), Error);
  EXPECT_THROW(r.Weighted({0.0, 0.0}), Error);
}

}  // namespace
}  // namespace choreo::synth
