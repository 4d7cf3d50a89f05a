// Dance assembly, the paper's synthesis (Sec. III-F; docs/architecture.md, Generation step 4; its
// phase is still called "synthesis" in timings): the chosen segments time-warped onto the
// song's beat intervals with the motion splines (ResampleSegment), each segment that does not
// continue the previous one in its source turned about the vertical axis and moved so that it
// starts where the previous one ended (the T of Eq. 3, from AlignPoses), the junction blended
// (BlendTransition, 5 + 5 -> 3 frames, no frame moves), and the time before the first beat and
// after the last filled from the source dances around the first and last segments, so the dance is
// exactly as long as the song.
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
#include "search/foot_lock.h"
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

// How non-consecutive junctions are smoothed.
enum class SeamKind {
  kBlend,        // the paper's: BlendTransition, `transition` frames around the junction
  kInertialize,  // motion matching's: Inertialize with `half_life_seconds`
};

inline constexpr double kDefaultSeamHalfLife = 0.05;  // seconds
// A leash much tighter than how far the corpus's own dances travel (up to 1.3 m in 13 s) engages
// all the time and slides planted feet: at 0.6 m and 0.4 m/s PFC on the real songs was 0.044,
// at 1.0 m and 0.2 m/s 0.021 (no leash: 0.011, but 2.4 m of wander).
inline constexpr double kDefaultFloorRadius = 1.0;  // metres
// How much a half-time unit slows into each of its song beats (AssemblySettings::half_time_accent).
inline constexpr double kDefaultHalfTimeAccent = 0.5;
inline constexpr double kDefaultFloorPull = 0.2;  // metres per second

struct AssemblySettings {
  motion::TransitionSettings transition;  // the paper's 5 + 5 -> 3 frames
  bool blend = true;                      // smooth non-consecutive junctions
  SeamKind seam = SeamKind::kInertialize;
  double half_life_seconds = kDefaultSeamHalfLife;  // inertialization's decay, > 0
  // The floor: where the pelvis is farther than `floor_radius` (horizontally) from its first
  // position, the whole body is drawn back towards it at up to `floor_pull` m/s (a soft leash,
  // so the root does not random-walk away over many junctions); floor_radius 0: off.
  double floor_radius = kDefaultFloorRadius;
  double floor_pull = kDefaultFloorPull;
  // Planted feet stay where they landed through seams and the leash (foot_lock.h).
  FootLockSettings foot_lock;
  // A half-time unit (one source beat over two song beats) plays each half of its source beat
  // over one song beat, eased so that the motion slows by this share into each song beat: the
  // middle song beat gets a pause (a kinematic beat) instead of falling mid-stroke. Range
  // [0, 0.9]; 0: a uniform time-warp.
  double half_time_accent = kDefaultHalfTimeAccent;

  void Validate() const;  // Error(kUsage) naming the option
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
  double stretch = 1.0;     // output frames / source frames (L_in / L_src) of its unit
  bool transition = false;  // a transition was blended (or inertialized) at start_frame
  // Beat multiples: the song beat intervals and source beat intervals its unit maps onto each
  // other (1 and 1 normally; 2 song beats over 1 source beat in half time, 1 over 2 in double
  // time), and which of the unit's song intervals this is (0 or 1 in half time). In half time
  // the source frames are the share of the source beat that falls in this interval; in double
  // time they span both source beats (the inner one at `inner_source_beat`).
  int song_beats = 1;
  int source_beats = 1;
  int part = 0;
  int inner_source_beat = -1;  // source frame of the inner source beat in double time, or -1
};

struct AssembledDance {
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

// `path` holds one DP state per input segment of `song` (a unit id of DecodeUnit over the
// pool's candidates; without beat multiples the candidate), empty when the song has fewer than
// two beats: then `fallback` names the candidate whose dance plays at its own speed.
AssembledDance AssembleDance(const storage::DatabaseIndex& index, TrackCache& tracks,
                             const SongAnalysis& song, const CandidatePool& pool,
                             const std::vector<int>& path, const InitialPose* initial,
                             const AssemblySettings& settings, int fallback = 0);

}  // namespace choreo::search
