#include "indexer/segments.h"

#include "core/stats/histogram.h"

namespace choreo::indexer {

std::vector<int> BeatsInside(const std::vector<int>& beats, int frame_count) {
  std::vector<int> inside;
  for (int b : beats) {
    if (b >= 0 && b < frame_count && (inside.empty() || b > inside.back())) inside.push_back(b);
  }
  return inside;
}

std::vector<SegmentSpan> CutAtBeats(const std::vector<int>& beats) {
  std::vector<SegmentSpan> segments;
  for (std::size_t i = 0; i + 1 < beats.size(); ++i) segments.push_back({beats[i], beats[i + 1]});
  return segments;
}

void SegmentLabelCounts(const std::uint16_t* labels, const SegmentSpan& segment, int clusters,
                        float* counts) {
  stats::AccumulateLabelCounts(labels + segment.first_frame,
                               static_cast<std::size_t>(segment.last_frame - segment.first_frame),
                               clusters, counts);
}

}  // namespace choreo::indexer
