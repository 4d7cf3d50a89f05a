#include "search/assembly.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/motion/forward_kinematics.h"
#include "core/motion/pose_alignment.h"
#include "core/motion/resample.h"
#include "search/dp_solver.h"

namespace choreo::search {
namespace {

using motion::HorizontalTransform;
using motion::kJointCount;

void CopyFrame(const motion::Motion& from, int source, motion::Motion* to, int target) {
  to->root_positions[target] = from.root_positions[source];
  std::copy_n(from.local_rotations.begin() + std::ptrdiff_t(source) * kJointCount, kJointCount,
              to->local_rotations.begin() + std::ptrdiff_t(target) * kJointCount);
}

std::vector<double> WorldJoints(const motion::Motion& m, int frame) {
  std::vector<double> xyz(kJointCount * 3);
  motion::ForwardKinematicsPose(m.root_positions[frame],
                                m.local_rotations.data() + std::size_t(frame) * kJointCount,
                                xyz.data());
  return xyz;
}

std::vector<double> ToDouble(const float* joints) {
  return std::vector<double>(joints, joints + kJointCount * 3);
}

// Frames [first, last] of `to` from `from` at the source's own speed, starting at source frame
// `source_start` (clamped to the source: the first or last frame holds), then placed by `t`.
void FillAtOwnSpeed(const motion::Motion& from, int source_start, const HorizontalTransform& t,
                    motion::Motion* to, int first, int last) {
  for (int f = first; f <= last; ++f) {
    const int source = std::clamp(source_start + (f - first), 0, from.FrameCount() - 1);
    CopyFrame(from, source, to, f);
  }
  motion::ApplyTransform(t, to, first, last + 1);
}

PlacedSegment Fill(const storage::SegmentRecord& seg, int first, int last, int source_first,
                   const motion::Motion& from) {
  PlacedSegment p;
  p.start_frame = first;
  p.end_frame = last;
  p.track = seg.track;
  p.source_first_frame = std::clamp(source_first, 0, from.FrameCount() - 1);
  p.source_last_frame = std::clamp(source_first + (last - first), 0, from.FrameCount() - 1);
  return p;
}

// Inertialization from a still initial pose into frames [0, end): the dance starts in the pose
// and the offset decays with `half_life` frames (motion::Inertialize, the pose held for the two
// frames it extrapolates from).
void EaseInFromPose(const InitialPose& pose, int end, double half_life, motion::Motion* m) {
  motion::Motion padded;
  padded.fps = m->fps;
  padded.Resize(m->FrameCount() + 2);
  for (int f = 0; f < 2; ++f) {
    padded.root_positions[f] = pose.root;
    std::copy(pose.rotations.begin(), pose.rotations.end(), &padded.Rotation(f, 0));
  }
  for (int f = 0; f < m->FrameCount(); ++f) CopyFrame(*m, f, &padded, f + 2);
  motion::Inertialize(&padded, 2, end + 2, half_life);
  for (int f = 0; f < end; ++f) CopyFrame(padded, f + 2, m, f);
}

// Smooths every junction (output frames, ascending) and marks the beat interval starting there.
void SmoothSeams(const AssemblySettings& settings, const std::vector<int>& junctions,
                 AssembledDance* out) {
  const int frames = out->motion.FrameCount();
  for (std::size_t n = 0; n < junctions.size(); ++n) {
    const int junction = junctions[n];
    if (settings.seam == SeamKind::kBlend) {
      motion::BlendTransition(&out->motion, junction, settings.transition);
    } else {
      const int end = n + 1 < junctions.size() ? junctions[n + 1] : frames;
      motion::Inertialize(&out->motion, junction, end,
                          settings.half_life_seconds * out->motion.fps);
    }
    for (PlacedSegment& p : out->segments) {
      if (p.start_frame == junction) p.transition = true;
    }
  }
}

// The soft leash of AssemblySettings::floor_radius: a horizontal offset, carried from frame to
// frame, that moves the body towards its first position while it is outside the radius, at a
// speed growing with how far outside it is (4 / s times the excess, at most floor_pull), so the
// velocity it adds changes smoothly.
void KeepOnTheFloor(const AssemblySettings& settings, motion::Motion* m) {
  const int frames = m->FrameCount();
  if (frames == 0) return;
  constexpr double kGain = 4.0;  // 1 / s
  const Eigen::Vector2d centre(m->root_positions[0].x(), m->root_positions[0].z());
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
  for (int f = 0; f < frames; ++f) {
    Eigen::Vector3d& root = m->root_positions[f];
    const Eigen::Vector2d at = Eigen::Vector2d(root.x(), root.z()) + offset;
    const Eigen::Vector2d away = at - centre;
    const double excess = away.norm() - settings.floor_radius;
    if (excess > 0.0) {
      const double speed = std::min(settings.floor_pull, kGain * excess);
      offset -= away.normalized() * std::min(excess, speed / m->fps);
    }
    root.x() += offset.x();
    root.z() += offset.y();
  }
}

// Source times for a half-time unit: `source_length` source frames from `first` over `length`
// output frames whose middle song beat is at output frame `middle`. Each half of the source beat
// fills one song beat, eased (x - a sin(2 pi x) / 2 pi) so that the motion slows by `accent` into
// each song beat: the middle beat gets the pause, and so the kinematic beat, that the source's
// own beats have, instead of falling mid-stroke.
std::vector<double> HalfTimeWarp(int first, int source_length, int middle, int length,
                                 double accent) {
  std::vector<double> times(std::size_t(length) + 1);
  const double half = 0.5 * source_length;
  for (int k = 0; k <= length; ++k) {
    const bool second = k > middle;
    const double x = second ? double(k - middle) / (length - middle) : double(k) / middle;
    const double eased = x - accent * std::sin(2.0 * M_PI * x) / (2.0 * M_PI);
    times[std::size_t(k)] = first + (second ? half : 0.0) + half * eased;
  }
  times.back() = first + source_length;  // exactly the next source beat
  return times;
}

// Where the first segment (its first pose's world joints) starts from an initial pose. By its
// feet (ankles and toes), with the feet locked: the lock holds them where the pose stands through
// the lead-in, so the segment's stance should be there too. Else Eq. 3 over the whole body.
HorizontalTransform PlaceOnPose(const InitialPose& pose, const float* first_joints, bool by_feet) {
  static constexpr int kFeet[] = {motion::kLeftAnkle, motion::kLeftToes, motion::kRightAnkle,
                                  motion::kRightToes};
  const std::vector<double> start = ToDouble(pose.joints.data());
  const std::vector<double> first = ToDouble(first_joints);
  return (by_feet ? motion::AlignJoints(start.data(), first.data(), kFeet, 4)
                  : motion::AlignPoses(start.data(), first.data()))
      .transform;
}

// The state AssembleDance carries from step to step, and the steps.
struct Assembly {
  const storage::DatabaseIndex& index;
  TrackCache& tracks;
  const SongAnalysis& song;
  const CandidatePool& pool;
  const std::vector<int>& path;
  const InitialPose* initial;
  const AssemblySettings& settings;
  AssembledDance out;
  std::vector<HorizontalTransform> placement;  // per beat interval
  std::vector<int> junctions;                  // output frames
  int previous_last = -1;                      // the candidate the last placed unit ended with

  // An output of the song's length, at its frame rate.
  Assembly(const storage::DatabaseIndex& db, TrackCache& cache, const SongAnalysis& analysis,
           const CandidatePool& candidates, const std::vector<int>& units, const InitialPose* pose,
           const AssemblySettings& assembly)
      : index(db),
        tracks(cache),
        song(analysis),
        pool(candidates),
        path(units),
        initial(pose),
        settings(assembly) {
    out.motion.fps = song.fps;
    out.motion.Resize(song.frame_count);
  }

  void DanceWholeSong(int fallback);
  void PlaceUnits();
  void PlaceUnit(int i, const Unit& unit);
  void RecordUnit(int i, int span, int c, int last, int length, int source_length);
  void LeadIn(bool ease_in);
  void FillAfterLastBeat();
  void Finish(bool ease_in);
  // A half-time unit (span 2) warped by HalfTimeWarp rather than uniformly.
  bool AccentsHalfTime(int span) const { return span == 2 && settings.half_time_accent > 0.0; }
};

// Fewer than two beats: one dance at its own speed for the whole song.
void Assembly::DanceWholeSong(int fallback) {
  const int F = song.frame_count;
  const int c = std::clamp(fallback, 0, pool.size() - 1);
  const storage::SegmentRecord& seg = index.segments[pool.segments[c]];
  const auto source = tracks.Motion(seg.track);
  HorizontalTransform t;
  // Eq. 3 over the whole body: no seams, no leash, so no foot lock here (Finish does not run).
  if (initial) {
    t = PlaceOnPose(*initial, pool.first_joints.data() + std::size_t(c) * kJointCount * 3, false);
  }
  FillAtOwnSpeed(*source, seg.first_frame, t, &out.motion, 0, F - 1);
  out.fills.push_back(Fill(seg, 0, F - 1, seg.first_frame, *source));
  out.fills.back().candidate = c;
  out.fills.back().segment = pool.segments[c];
}

void Assembly::PlaceUnits() {
  const int C = pool.size();
  for (int i = 0; i < song.segments(); ++i) {
    const Unit unit = DecodeUnit(path[i], C);
    if (unit.kind == UnitKind::kHalfTimeSecond) continue;  // placed with its first half
    PlaceUnit(i, unit);
  }
}

// The unit starting at beat interval i (two intervals at half time), its source warped onto the
// song's beats and placed.
void Assembly::PlaceUnit(int i, const Unit& unit) {
  const int M = song.segments();
  const int C = pool.size();
  const std::vector<int>& beats = song.beats;
  const int span = unit.kind == UnitKind::kHalfTimeFirst ? 2 : 1;
  const int c = unit.candidate;
  const int last = unit.kind == UnitKind::kDoubleTime ? c + 1 : c;
  Require(last < C && (last == c || pool.predecessor[last] == c), ErrorKind::kInternal,
          "assembly: a double-time unit without its continuation");
  Require(span == 1 || (i + 1 < M && path[i + 1] == EncodeUnit(UnitKind::kHalfTimeSecond, c, C)),
          ErrorKind::kInternal, "assembly: a half-time unit without its second half");
  const int s = pool.segments[c];
  const storage::SegmentRecord& seg = index.segments[s];
  const storage::SegmentRecord& last_seg = index.segments[pool.segments[last]];
  const auto source = tracks.Motion(seg.track);
  const int source_length = last_seg.last_frame - seg.first_frame;
  const int length = beats[i + span] - beats[i];
  const bool continues = i > 0 && pool.predecessor[c] == previous_last && previous_last >= 0;
  previous_last = last;
  if (i == 0) {
    if (initial)
      placement[0] = PlaceOnPose(*initial, index.SegmentFirstJoints(s), settings.foot_lock.enabled);
  } else if (continues) {
    placement[i] = placement[i - 1];
  } else {
    // Start where the previous segment ended: map this segment's first pose onto the pose
    // now at the junction frame.
    placement[i] = motion::AlignPoses(WorldJoints(out.motion, beats[i]).data(),
                                      ToDouble(index.SegmentFirstJoints(s)).data())
                       .transform;
    junctions.push_back(beats[i]);
  }
  if (span == 2) placement[i + 1] = placement[i];
  const motion::Motion warped =
      AccentsHalfTime(span)
          ? motion::ResampleAt(*source,
                               HalfTimeWarp(seg.first_frame, source_length, beats[i + 1] - beats[i],
                                            length, settings.half_time_accent))
          : motion::ResampleSegment(*source, seg.first_frame, source_length + 1, length + 1);
  for (int k = 0; k <= length; ++k) CopyFrame(warped, k, &out.motion, beats[i] + k);
  motion::ApplyTransform(placement[i], &out.motion, beats[i], beats[i + span] + 1);
  RecordUnit(i, span, c, last, length, source_length);
}

// The PlacedSegment records of a unit placed by PlaceUnit: one per song beat interval.
void Assembly::RecordUnit(int i, int span, int c, int last, int length, int source_length) {
  const std::vector<int>& beats = song.beats;
  const int s = pool.segments[c];
  const storage::SegmentRecord& seg = index.segments[s];
  PlacedSegment p;
  p.candidate = c;
  p.segment = s;
  p.track = seg.track;
  p.stretch = double(length) / source_length;
  p.song_beats = span;
  p.source_beats = last == c ? 1 : 2;
  if (last != c) p.inner_source_beat = seg.last_frame;
  for (int part = 0; part < span; ++part) {
    p.part = part;
    p.start_frame = beats[i + part];
    p.end_frame = beats[i + part + 1];
    // The source frames this song interval plays (its share of a half-time source beat: up to
    // the source time on the middle song beat, which the accent puts at the source beat's middle).
    const auto source_at = [&](int frame) {
      if (AccentsHalfTime(span) && frame == beats[i + 1])
        return seg.first_frame + int(std::lround(0.5 * source_length));
      return seg.first_frame + int(std::lround((frame - beats[i]) / p.stretch));
    };
    p.source_first_frame = source_at(p.start_frame);
    p.source_last_frame = source_at(p.end_frame);
    out.segments.push_back(p);
  }
}

// Before the first beat: the first segment's own lead-in in its source. From an initial pose,
// the paper's blend bridges that pose to the first segment's first pose with a spline (both
// feet glide); with inertialized seams (`ease_in`) the lead-in plays and eases in from the pose.
void Assembly::LeadIn(bool ease_in) {
  const storage::SegmentRecord& seg =
      index.segments[pool.segments[DecodeUnit(path.front(), pool.size()).candidate]];
  const auto source = tracks.Motion(seg.track);
  const int b0 = song.beats.front();
  if (initial && !ease_in) {
    motion::Motion ends;
    ends.fps = song.fps;
    ends.Resize(2);
    ends.root_positions[0] = initial->root;
    std::copy(initial->rotations.begin(), initial->rotations.end(), ends.local_rotations.begin());
    CopyFrame(out.motion, b0, &ends, 1);
    const motion::Motion bridge = motion::ResampleSegment(ends, 0, 2, b0 + 1);
    for (int f = 0; f < b0; ++f) CopyFrame(bridge, f, &out.motion, f);
    PlacedSegment p;
    p.start_frame = 0;
    p.end_frame = b0 - 1;
    p.stretch = double(b0);
    out.fills.push_back(p);
  } else {
    FillAtOwnSpeed(*source, seg.first_frame - b0, placement.front(), &out.motion, 0, b0 - 1);
    out.fills.push_back(Fill(seg, 0, b0 - 1, seg.first_frame - b0, *source));
  }
}

// After the last beat: the last segment's source goes on at its own speed.
void Assembly::FillAfterLastBeat() {
  const int F = song.frame_count;
  const int b = song.beats.back();
  const storage::SegmentRecord& seg = index.segments[pool.segments[previous_last]];
  const auto source = tracks.Motion(seg.track);
  FillAtOwnSpeed(*source, seg.last_frame + 1, placement.back(), &out.motion, b + 1, F - 1);
  out.fills.push_back(Fill(seg, b + 1, F - 1, seg.last_frame + 1, *source));
}

// Seams, the ease-in from the initial pose, the floor's leash and the foot lock.
void Assembly::Finish(bool ease_in) {
  const int F = song.frame_count;
  const std::vector<int>& beats = song.beats;
  // From an initial pose, the spline bridge meets the first segment at the first beat.
  if (initial && !ease_in && beats.front() > 1) junctions.insert(junctions.begin(), beats.front());
  const bool moves_body = settings.blend || settings.floor_radius > 0.0;
  const motion::Motion assembled =
      settings.foot_lock.enabled && moves_body ? out.motion : motion::Motion{};
  if (ease_in) {
    // Mostly converged by the first beat (8 % left after three half-lives), never faster than a
    // seam.
    const double half_life = std::max(settings.half_life_seconds * song.fps, beats.front() / 3.0);
    EaseInFromPose(*initial, junctions.empty() ? F : junctions.front(), half_life, &out.motion);
  }
  if (settings.blend) SmoothSeams(settings, junctions, &out);
  if (settings.floor_radius > 0.0) KeepOnTheFloor(settings, &out.motion);
  if (settings.foot_lock.enabled && moves_body)
    LockFeet(assembled, settings.foot_lock, &out.motion);
}

}  // namespace

void AssemblySettings::Validate() const {
  Require(half_life_seconds > 0 && std::isfinite(half_life_seconds), ErrorKind::kUsage,
          "--seam-half-life must be > 0 seconds");
  Require(floor_radius >= 0 && std::isfinite(floor_radius), ErrorKind::kUsage,
          "--floor-radius must be >= 0 metres (0: off)");
  Require(floor_pull > 0 && std::isfinite(floor_pull), ErrorKind::kUsage,
          "--floor-pull must be > 0 metres per second");
  Require(transition.blend_frames >= 1, ErrorKind::kUsage, "--blend-frames must be >= 1");
  Require(half_time_accent >= 0 && half_time_accent <= 0.9, ErrorKind::kUsage,
          "--half-time-accent must be in [0, 0.9] (0: a uniform time-warp)");
  foot_lock.Validate();
}

TrackCache::TrackCache(const storage::DatabaseIndex& index, std::size_t capacity)
    : index_(index), capacity_(std::max<std::size_t>(capacity, 1)) {}

std::shared_ptr<const motion::Motion> TrackCache::Motion(int track) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = entries_.find(track);
  if (it != entries_.end()) {
    it->second.used = ++clock_;
    return it->second.motion;
  }
  auto loaded = std::make_shared<const motion::Motion>(
      std::move(storage::ReadTrackFrames(index_, track).motion));
  if (entries_.size() >= capacity_) {  // evict the least recently used
    auto oldest = entries_.begin();
    for (auto e = entries_.begin(); e != entries_.end(); ++e) {
      if (e->second.used < oldest->second.used) oldest = e;
    }
    entries_.erase(oldest);
  }
  entries_[track] = {loaded, ++clock_};
  return loaded;
}

AssembledDance AssembleDance(const storage::DatabaseIndex& index, TrackCache& tracks,
                             const SongAnalysis& song, const CandidatePool& pool,
                             const std::vector<int>& path, const InitialPose* initial,
                             const AssemblySettings& settings, int fallback) {
  const double db_fps = index.typed_settings.fps;
  Require(std::abs(db_fps - song.fps) < 1e-9, ErrorKind::kInvalidInput,
          index.folder + ": the database is at " + std::to_string(db_fps) +
              " fps, the song was analysed at " + std::to_string(song.fps) + " fps");
  const int M = song.segments();
  Require(static_cast<int>(path.size()) == M, ErrorKind::kInternal,
          "assembly: the path does not have one candidate per beat interval");
  Require(pool.size() > 0, ErrorKind::kInternal, "assembly: empty candidate pool");
  Assembly a(index, tracks, song, pool, path, initial, settings);
  if (M == 0) {  // fewer than two beats
    a.DanceWholeSong(fallback);
    return std::move(a.out);
  }
  a.placement.resize(M);
  a.PlaceUnits();
  // From an initial pose with inertialized seams, the lead-in eases in from the pose.
  const bool ease_in = initial && settings.blend && settings.seam == SeamKind::kInertialize;
  if (song.beats.front() > 0) a.LeadIn(ease_in);
  if (song.beats.back() < song.frame_count - 1) a.FillAfterLastBeat();
  a.Finish(ease_in);
  return std::move(a.out);
}

}  // namespace choreo::search
