#include "eval/entry_source.h"

#include "core/error.h"
#include "core/motion/forward_kinematics.h"
#include "storage/motion_io.h"

namespace choreo::eval {

EntrySource::EntrySource(std::vector<MotionEntry> entries, std::vector<DanceProvenance> provenance,
                         std::map<std::string, std::vector<int>> beats)
    : entries_(std::move(entries)), provenance_(std::move(provenance)), beats_(std::move(beats)) {
  provenance_.resize(entries_.size());
}

metrics::EvaluationMotion EntrySource::Load(int i) const {
  const MotionEntry& e = entries_[std::size_t(i)];
  metrics::EvaluationMotion m;
  m.name = e.name;
  motion::Motion motion;
  if (e.database) {
    const storage::DatabaseIndex& db = *e.database;
    motion = storage::ReadTrackFrames(db, e.track).motion;
    m.music_beats = db.tracks[std::size_t(e.track)].beat_frames;
  } else {
    motion = storage::ReadMotion(e.file);
    if (!e.music.empty()) m.music_beats = beats_.at(e.music);
  }
  Require(motion.FrameCount() > 0, ErrorKind::kInvalidInput, e.name + ": the motion is empty");
  m.fps = motion.fps;
  m.joints = motion::ForwardKinematics(motion);
  if (!e.provenance.empty()) m.junctions = provenance_[std::size_t(i)].junctions;
  return m;
}

}  // namespace choreo::eval
