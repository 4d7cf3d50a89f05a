#include "indexer/segments.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace choreo::indexer {
namespace {

TEST(Segments, BeatToBeatWithSharedFrames) {
  EXPECT_EQ(BeatsInside({-3, 0, 10, 10, 25, 40, 60}, 41), (std::vector<int>{0, 10, 25, 40}));
  const std::vector<SegmentSpan> s = CutAtBeats({0, 10, 25, 40});
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].first_frame, 0);
  EXPECT_EQ(s[0].last_frame, 10);
  EXPECT_EQ(s[1].first_frame, 10);  // the previous segment's last frame
  EXPECT_EQ(s[2].last_frame, 40);
  EXPECT_TRUE(CutAtBeats({7}).empty());
  EXPECT_TRUE(CutAtBeats({}).empty());
}

TEST(Segments, HistogramCountsTheBeatInterval) {
  const std::vector<std::uint16_t> labels = {0, 1, 1, 2, 2, 2, 0};
  std::vector<float> counts(3, 0.0f);
  SegmentLabelCounts(labels.data(), {1, 5}, 3, counts.data());  // frames 1..4
  EXPECT_EQ(counts, (std::vector<float>{0, 2, 2}));
  EXPECT_THROW(SegmentLabelCounts(labels.data(), {0, 6}, 2, counts.data()), Error);
}

}  // namespace
}  // namespace choreo::indexer
