#include "indexer/track_builder.h"

#include "core/error.h"
#include "core/motion/forward_kinematics.h"
#include "core/stats/codebook.h"
#include "indexer/motion_source.h"
#include "indexer/segments.h"

namespace choreo::indexer {

namespace {
constexpr std::size_t kJointValues = motion::kJointCount * 3;
}

storage::ShardTrack BuildShardTrack(const PlannedTrack& track,
                                    const std::vector<std::uint16_t>& music_labels, int clusters,
                                    double pdf_epsilon, double fps) {
  motion::Motion m = LoadMotionFile(track.path, fps);
  Require(m.FrameCount() >= track.frame_count, ErrorKind::kInvalidInput,
          track.path + ": now has " + std::to_string(m.FrameCount()) + " frames, " +
              std::to_string(track.frame_count) +
              " when the build began (changed during the build?)");
  Require(music_labels.size() >= std::size_t(track.frame_count), ErrorKind::kInternal,
          track.name + ": music shorter than the aligned length");
  const std::size_t frames = static_cast<std::size_t>(track.frame_count);
  m.root_positions.resize(frames);
  m.local_rotations.resize(frames * motion::kJointCount);
  const motion::JointPositions joints = motion::ForwardKinematics(m);

  storage::ShardTrack out;
  storage::TrackRecord& r = out.record;
  r.name = track.name;
  r.source = track.display;
  r.music = track.music;
  r.frame_count = track.frame_count;
  r.first_segment = track.first_segment;
  r.segment_count = track.segment_count();
  r.beat_frames = track.beats;

  out.root_positions.reserve(frames * 3);
  out.rotations.reserve(frames * motion::kJointCount * 4);
  for (std::size_t f = 0; f < frames; ++f) {
    const Eigen::Vector3d& p = m.root_positions[f];
    out.root_positions.insert(out.root_positions.end(), {float(p.x()), float(p.y()), float(p.z())});
    for (int j = 0; j < motion::kJointCount; ++j) {
      const Eigen::Quaterniond& q = m.Rotation(int(f), j);
      out.rotations.insert(out.rotations.end(),
                           {float(q.w()), float(q.x()), float(q.y()), float(q.z())});
    }
  }
  out.joints.assign(joints.xyz.begin(), joints.xyz.end());
  out.labels.assign(music_labels.begin(), music_labels.begin() + track.frame_count);
  out.pdf = stats::LabelPdf(out.labels.data(), frames, clusters, pdf_epsilon);

  for (const SegmentSpan& span : CutAtBeats(track.beats)) {
    out.segments.push_back({track.index, span.first_frame, span.last_frame});
    const std::size_t at = out.histograms.size();
    out.histograms.resize(at + std::size_t(clusters), 0.0f);
    SegmentLabelCounts(out.labels.data(), span, clusters, out.histograms.data() + at);
    const auto first = out.joints.begin() + std::ptrdiff_t(span.first_frame * kJointValues);
    const auto last = out.joints.begin() + std::ptrdiff_t(span.last_frame * kJointValues);
    out.first_joints.insert(out.first_joints.end(), first, first + kJointValues);
    out.last_joints.insert(out.last_joints.end(), last, last + kJointValues);
  }
  return out;
}

}  // namespace choreo::indexer
