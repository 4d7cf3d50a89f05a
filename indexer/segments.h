// Beat-to-beat segments (docs/architecture.md): a track is cut at its music's beats; segment i
// runs from beat i to beat i+1, both frames included, so consecutive segments share a frame and
// join with D_pose = 0. Frames before the first beat and after the last belong to no segment.
#pragma once

#include <cstdint>
#include <vector>

namespace choreo::indexer {

// The beats inside [0, frame_count), ascending and distinct.
std::vector<int> BeatsInside(const std::vector<int>& beats, int frame_count);

struct SegmentSpan {
  int first_frame = 0;
  int last_frame = 0;  // inclusive; the next segment's first frame
};

// Segments between consecutive beats (one fewer than the beats; none for fewer than two).
std::vector<SegmentSpan> CutAtBeats(const std::vector<int>& beats);

// Label counts of a segment over [first_frame, last_frame): the frames of its beat interval.
void SegmentLabelCounts(const std::uint16_t* labels, const SegmentSpan& segment, int clusters,
                        float* counts);

}  // namespace choreo::indexer
