// Candidate pool (docs/architecture.md, Generation step 1): all segments of the dances to the
// retrieved music pieces, as the structure of arrays the DP and the kernel read. Candidates that no
// input segment could use within the stretch limits are left out (they would only cost time).
#pragma once

#include <vector>

#include "storage/dance_database.h"

namespace choreo::search {

struct CandidatePool {
  int clusters = 0;
  std::vector<int> segments;        // C: database segment index, ascending
  std::vector<int> lengths;         // C: frames, last_frame - first_frame
  std::vector<float> histograms;    // C x clusters: label counts
  std::vector<int> predecessor;     // C: the candidate this one continues in its track, or -1
  std::vector<float> first_joints;  // C x 72: FK joints of the first frame (database)
  std::vector<float> last_joints;   // C x 72: of the last frame

  int size() const { return static_cast<int>(segments.size()); }
};

struct PoolSettings {
  double min_stretch = 0.5;  // the DP's limits (DpSettings)
  double max_stretch = 2.0;
  bool beat_multiples = false;  // a segment may also fill two input segments, or half of one
};

// The segments of every track of `music` (indices into index.music). With `input_lengths`
// (the song's beat intervals), segments whose stretch L_in / L_src fits no input segment within
// the limits (with beat multiples: nor two consecutive ones, nor one as half of a double-time
// pair, taking its partner as long as itself) are dropped, unless that would leave nothing; then
// every segment is kept (the DP falls back to the least-stretched ones and says so).
CandidatePool MakeCandidatePool(const storage::DatabaseIndex& index, const std::vector<int>& music,
                                const std::vector<int>& input_lengths,
                                const PoolSettings& settings = {});

}  // namespace choreo::search
