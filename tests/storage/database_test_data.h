// A small dance database written directly with the shard writer, for the storage tests.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/motion/forward_kinematics.h"
#include "storage/shard_writer.h"

namespace choreo::storage::testdata {

inline stats::Codebook SmallCodebook(int clusters) {
  stats::Codebook c;
  c.feature_dim = 34;
  c.pca_dim = 2;
  c.clusters = clusters;
  c.feature_mean.assign(34, 0.5f);
  c.feature_scale.assign(34, 2.0f);
  c.components.assign(2 * 34, 0.0f);
  c.components[0] = 1.0f;
  c.components[34 + 1] = 1.0f;
  for (int k = 0; k < clusters; ++k)
    c.centroids.push_back(0.1f * k), c.centroids.push_back(-0.3f * k);
  return c;
}

// A track of `frames` frames with beats every 20 frames; `track` is its global index.
inline ShardTrack MakeTrack(const std::string& name, int frames, int music, int track,
                            int first_segment, int clusters) {
  ShardTrack t;
  t.record.name = name;
  t.record.source = "motions/" + name + ".pkl";
  t.record.music = music;
  t.record.frame_count = frames;
  for (int b = 5; b < frames; b += 20) t.record.beat_frames.push_back(b);
  motion::Motion m;
  m.Resize(frames);
  for (int f = 0; f < frames; ++f) {
    m.root_positions[f] = Eigen::Vector3d(0.01 * f, 0.9, -0.02 * f);
    for (int j = 0; j < motion::kJointCount; ++j) {
      m.Rotation(f, j) = Eigen::Quaterniond(Eigen::AngleAxisd(
          0.01 * f + 0.1 * j + track, Eigen::Vector3d(0.3, 0.8, 0.1).normalized()));
    }
  }
  const motion::JointPositions joints = motion::ForwardKinematics(m);
  for (int f = 0; f < frames; ++f) {
    const Eigen::Vector3d& r = m.root_positions[f];
    t.root_positions.insert(t.root_positions.end(), {float(r.x()), float(r.y()), float(r.z())});
    for (int j = 0; j < motion::kJointCount; ++j) {
      const Eigen::Quaterniond& q = m.Rotation(f, j);
      t.rotations.insert(t.rotations.end(),
                         {float(q.w()), float(q.x()), float(q.y()), float(q.z())});
    }
    t.labels.push_back(std::uint16_t((f / 7 + track) % clusters));
  }
  t.joints.assign(joints.xyz.begin(), joints.xyz.end());
  t.pdf.assign(clusters, 1.0f / clusters);
  const auto& beats = t.record.beat_frames;
  t.record.first_segment = first_segment;
  for (std::size_t b = 0; b + 1 < beats.size(); ++b) {
    t.segments.push_back({track, beats[b], beats[b + 1]});
    std::vector<float> h(clusters, 0.0f);
    for (int f = beats[b]; f < beats[b + 1]; ++f) h[t.labels[f]] += 1;
    t.histograms.insert(t.histograms.end(), h.begin(), h.end());
    t.first_joints.insert(t.first_joints.end(), t.joints.begin() + beats[b] * 72,
                          t.joints.begin() + beats[b] * 72 + 72);
    t.last_joints.insert(t.last_joints.end(), t.joints.begin() + beats[b + 1] * 72,
                         t.joints.begin() + beats[b + 1] * 72 + 72);
  }
  t.record.segment_count = int(t.segments.size());
  return t;
}

// Two shards: tracks 0-1 (music 0 and 1) in shard 0, track 2 (music 0) in shard 1.
inline ManifestContent WriteSmallDatabase(const std::string& folder, int clusters = 4) {
  ManifestContent manifest;
  manifest.settings.codebook.clusters = clusters;
  manifest.codebook = SmallCodebook(clusters);
  const int frames[3] = {100, 61, 130};
  const int music[3] = {0, 1, 0};
  int segment = 0;
  std::vector<ShardTrack> tracks;
  for (int i = 0; i < 3; ++i) {
    tracks.push_back(
        MakeTrack("track" + std::to_string(i), frames[i], music[i], i, segment, clusters));
    segment += tracks.back().record.segment_count;
  }
  ShardContent a;
  a.index = 0;
  a.first_track = 0;
  a.first_segment = 0;
  a.clusters = clusters;
  a.build_key = "key-a";
  a.tracks = {tracks[0], tracks[1]};
  ShardContent b;
  b.index = 1;
  b.first_track = 2;
  b.first_segment = tracks[2].record.first_segment;
  b.clusters = clusters;
  b.build_key = "key-b";
  b.tracks = {tracks[2]};
  manifest.shards.push_back(WriteShard(folder, a));
  manifest.shards.push_back(WriteShard(folder, b));
  for (int m = 0; m < 2; ++m) {
    MusicRecord r;
    r.id = m == 0 ? "mBR0" : "mPO1";
    r.genre = m == 0 ? "BR" : "PO";
    r.source = "music/" + r.id + ".wav";
    r.frame_count = 200;
    r.tempo_bpm = 120;
    for (int k = 0; k < clusters; ++k)
      r.pdf.push_back(float(k + 1 + m) / float(clusters * (clusters + 1) / 2 + clusters * m));
    r.tracks = m == 0 ? std::vector<int>{0, 2} : std::vector<int>{1};
    manifest.music.push_back(r);
  }
  WriteManifest(folder, manifest);
  return manifest;
}

}  // namespace choreo::storage::testdata
