#include "search/candidate_pool.h"

#include <algorithm>
#include <string>

#include "core/error.h"
#include "core/motion/pose_distance.h"

namespace choreo::search {

CandidatePool MakeCandidatePool(const storage::DatabaseIndex& index, const std::vector<int>& music,
                                const std::vector<int>& input_lengths,
                                const PoolSettings& settings) {
  Require(settings.min_stretch > 0 && settings.min_stretch <= settings.max_stretch,
          ErrorKind::kUsage, "candidate pool: bad stretch limits");
  std::vector<int> all;
  for (int m : music) {
    Require(m >= 0 && m < int(index.music.size()), ErrorKind::kInternal,
            "candidate pool: music index " + std::to_string(m) + " is out of range");
    for (int t : index.music[m].tracks) {
      const storage::TrackRecord& track = index.tracks[t];
      for (int s = track.first_segment; s < track.first_segment + track.segment_count; ++s) {
        all.push_back(s);
      }
    }
  }
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());

  // Keep a segment if some input segment (or pair of consecutive ones) could use it.
  std::vector<int> sorted_inputs = input_lengths;
  std::sort(sorted_inputs.begin(), sorted_inputs.end());
  std::vector<int> sorted_pairs;
  for (std::size_t i = 0; settings.beat_multiples && i + 1 < input_lengths.size(); ++i) {
    sorted_pairs.push_back(input_lengths[i] + input_lengths[i + 1]);
  }
  std::sort(sorted_pairs.begin(), sorted_pairs.end());
  // Some L in `sorted` within [min * source, max * source]?
  const auto fits = [&](const std::vector<int>& sorted, double source) {
    const auto it = std::lower_bound(sorted.begin(), sorted.end(), settings.min_stretch * source);
    return it != sorted.end() && *it <= settings.max_stretch * source;
  };
  const auto usable = [&](int length) {
    if (sorted_inputs.empty()) return true;
    return fits(sorted_inputs, length) || fits(sorted_pairs, length) ||
           (settings.beat_multiples && fits(sorted_inputs, 2.0 * length));
  };
  std::vector<int> kept;
  for (int s : all) {
    const storage::SegmentRecord& seg = index.segments[s];
    if (usable(seg.last_frame - seg.first_frame)) kept.push_back(s);
  }
  if (kept.empty()) kept = all;

  CandidatePool pool;
  pool.clusters = index.clusters();
  const int C = static_cast<int>(kept.size());
  const int K = pool.clusters;
  pool.segments = kept;
  pool.lengths.resize(C);
  pool.histograms.resize(std::size_t(C) * K);
  pool.predecessor.assign(C, -1);
  pool.first_joints.resize(std::size_t(C) * motion::kPoseFloats);
  pool.last_joints.resize(std::size_t(C) * motion::kPoseFloats);
  for (int c = 0; c < C; ++c) {
    const int s = kept[c];
    const storage::SegmentRecord& seg = index.segments[s];
    pool.lengths[c] = seg.last_frame - seg.first_frame;
    std::copy_n(index.SegmentHistogram(s), K, pool.histograms.begin() + std::ptrdiff_t(c) * K);
    std::copy_n(index.SegmentFirstJoints(s), motion::kPoseFloats,
                pool.first_joints.begin() + std::ptrdiff_t(c) * motion::kPoseFloats);
    std::copy_n(index.SegmentLastJoints(s), motion::kPoseFloats,
                pool.last_joints.begin() + std::ptrdiff_t(c) * motion::kPoseFloats);
    // Segments of a track are consecutive in the database, so the predecessor is s - 1.
    if (c > 0 && kept[c - 1] == s - 1 && index.segments[s - 1].track == seg.track &&
        index.segments[s - 1].last_frame == seg.first_frame) {
      pool.predecessor[c] = c - 1;
    }
  }
  return pool;
}

}  // namespace choreo::search
