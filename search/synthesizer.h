// Synthesizer (DESIGN.md section 6, step 4): the chosen segments time-warped onto the song's beat
// intervals with the motion splines (ResampleSegment), each segment that does not continue the
// previous one in its source turned about the vertical axis and moved so that it starts where the
// previous one ended (the T of Eq. 3, from AlignPoses), the junction blended (BlendTransition,
// 5 + 5 -> 3 frames, no frame moves), and the time before the first beat and after the last
// filled from the source dances around the first and last segments, so the dance is exactly as
// long as the song.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/motion/motion.h"
#include "core/motion/transition.h"
#include "search/candidate_pool.h"
#include "search/song_analysis.h"
#include "storage/dance_database.h"

namespace choreo::search {

// Per-frame motion of the database's tracks, loaded on first use and kept (a bounded cache,
// shared by the songs of a batch). Thread-safe; HDF5 reads are serialised by storage.
class TrackCache {
 public:
  explicit TrackCache(const storage::DatabaseIndex& index, std::size_t capacity = 256);
  std::shared_ptr<const motion::Motion> Motion(int track);

 private:
  const storage::DatabaseIndex& index_;
  std::size_t capacity_;
  std::mutex mutex_;
  std::uint64_t clock_ = 0;
  struct Entry {
    std::shared_ptr<const motion::Motion> motion;
    std::uint64_t used = 0;
  };
  std::map<int, Entry> entries_;
};

struct SynthesisSettings {
  motion::TransitionSettings transition;  // the paper's 5 + 5 -> 3 frames
  bool blend = true;                      // blend non-consecutive junctions
};

// Where one stretch of output frames came from (the provenance of a beat interval or a fill).
struct PlacedSegment {
  int start_frame = 0;  // output frames [start_frame, end_frame], inclusive; beat intervals share
  int end_frame = 0;    // their boundary frame with the next interval
  int candidate = -1;   // pool index (-1 for fills)
  int segment = -1;     // database segment (-1 for fills)
  int track = -1;       // database track
  int source_first_frame = 0;
  int source_last_frame = 0;
  double stretch = 1.0;     // output frames / source frames (L_in / L_src)
  bool transition = false;  // a transition was blended at start_frame
};

struct Synthesis {
  motion::Motion motion;                // song.frame_count frames at song.fps
  std::vector<PlacedSegment> segments;  // one per beat interval
  std::vector<PlacedSegment> fills;     // before the first beat, after the last (if any)
};

// An initial pose to start from: one pose and its FK joints (world, metres).
struct InitialPose {
  Eigen::Vector3d root;
  std::vector<Eigen::Quaterniond> rotations;  // kJointCount
  std::vector<float> joints;                  // kJointCount x 3
};

// `path` holds one pool candidate per input segment of `song` (empty when the song has fewer
// than two beats: then `fallback` names the candidate whose dance plays at its own speed).
Synthesis Synthesize(const storage::DatabaseIndex& index, TrackCache& tracks,
                     const SongAnalysis& song, const CandidatePool& pool,
                     const std::vector<int>& path, const InitialPose* initial,
                     const SynthesisSettings& settings, int fallback = 0);

}  // namespace choreo::search
