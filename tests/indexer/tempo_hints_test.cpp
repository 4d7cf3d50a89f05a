#include "indexer/tempo_hints.h"

#include <gtest/gtest.h>

namespace choreo::indexer {
namespace {

// REFERENCE.md section 5: int(name[3]) * 10 + 80, or * 5 + 110 for mHO.
TEST(TempoHints, AistRule) {
  EXPECT_EQ(AistStartBpm("mBR0"), 80.0);
  EXPECT_EQ(AistStartBpm("mBR5"), 130.0);
  EXPECT_EQ(AistStartBpm("mKR9"), 170.0);
  EXPECT_EQ(AistStartBpm("mHO0"), 110.0);
  EXPECT_EQ(AistStartBpm("mHO3"), 125.0);
  EXPECT_FALSE(AistStartBpm("song").has_value());
  EXPECT_FALSE(AistStartBpm("mBRx").has_value());
  EXPECT_FALSE(AistStartBpm("mBR10").has_value());
}

}  // namespace
}  // namespace choreo::indexer
