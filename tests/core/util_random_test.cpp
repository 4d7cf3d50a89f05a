// Seeded randomness with our own distributions: reproducible, in range, roughly right.
#include "core/util/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "core/error.h"

namespace choreo::util {
namespace {

TEST(UtilRandom, SameSeedSameStream) {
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

// The synthetic corpus and the k-means seeds are made of these streams: they must not change
// (the values are those of the synthesizers' generator before it moved here).
TEST(UtilRandom, StreamsArePinned) {
  Random r(5489);
  EXPECT_EQ(r.Uniform(), 0.7868209548678019);
  EXPECT_EQ(r.Below(1000), 908u);
  EXPECT_EQ(r.Normal(), 1.4873239934136901);
  EXPECT_EQ(r.Weighted({1.0, 2.0, 3.0}), 0);
  EXPECT_EQ(MixSeed(3, 4), 3992596847233833366ull);
}

TEST(UtilRandom, DistributionsStayInRangeWithTheRightMoments) {
  Random r(7);
  const int n = 20000;
  double sum = 0, sum2 = 0;
  int counts[5] = {0, 0, 0, 0, 0};
  int chosen[3] = {0, 0, 0};
  for (int i = 0; i < n; ++i) {
    const double u = r.Uniform(2.0, 3.0);
    ASSERT_GE(u, 2.0);
    ASSERT_LT(u, 3.0);
    const std::uint64_t k = r.Below(5);
    ASSERT_LT(k, 5u);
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

TEST(UtilRandom, BelowCoversWideBounds) {
  // Bounds past 2^63 (k-means and the codebook draw indices of any size): about half the
  // accepted values lie in the upper half of the range.
  Random r(11);
  const std::uint64_t n = (std::uint64_t{1} << 63) + 12345;
  int upper = 0;
  for (int i = 0; i < 2000; ++i) {
    const std::uint64_t x = r.Below(n);
    ASSERT_LT(x, n);
    upper += x >= n / 2;
  }
  EXPECT_NEAR(upper, 1000, 150);
  EXPECT_EQ(r.Below(1), 0u);
}

}  // namespace
}  // namespace choreo::util
