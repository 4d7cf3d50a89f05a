// The dance database `choreo index` builds and `choreo generate` reads (docs/indexer.md):
// a folder with HDF5 shards (shard-00000.h5, ...) and a manifest written last.
//
// Contract between indexer/ (writes it) and search/ (reads it). The reader loads the index
// eagerly (codebook, music PDFs, tracks, segments with their boundary poses: small) and the
// per-frame motion of a track lazily, from its shard, when the search needs it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/motion/motion.h"
#include "core/stats/codebook.h"
#include "storage/database_settings.h"

namespace choreo::storage {

inline constexpr int kDatabaseSchemaVersion = 1;

struct MusicRecord {
  std::string id;           // e.g. "mBR0", or the file stem for manifest corpora
  std::string genre;        // may be empty
  std::vector<float> pdf;   // clusters: label PDF of the whole piece, smoothed (no zero bin)
  std::vector<int> tracks;  // indices into DatabaseIndex::tracks
  // Provenance (additive): the analysed file as the corpus named it, its length and tempo.
  std::string source;
  int frame_count = 0;
  double tempo_bpm = 0.0;
};

struct TrackRecord {
  std::string name;       // sequence name, e.g. gBR_sBM_cAll_d04_mBR0_ch01
  int music = -1;         // index into DatabaseIndex::music
  int shard = -1;         // which shard holds its frames
  int frame_count = 0;    // after trimming motion and music to the shorter
  int first_segment = 0;  // its segments are [first_segment, first_segment + segment_count)
  int segment_count = 0;
  std::vector<int> beat_frames;  // the music's beats inside [0, frame_count), ascending
  std::string source;            // the motion file, relative to the corpus folder when inside it
};

// A beat-to-beat piece of a track: frames [first_frame, last_frame] (track-local, inclusive).
// Consecutive segments of a track share a frame: one's last_frame is the next one's first_frame.
// first_frame and last_frame are consecutive beats of the track's music.
struct SegmentRecord {
  int track = -1;
  int first_frame = 0;
  int last_frame = 0;
};

// One shard file as the manifest lists it (additive to the contract: for `choreo info`).
struct ShardRecord {
  std::string file;  // name inside the database folder: shard-00000.h5
  std::uint64_t bytes = 0;
  std::string checksum;  // "xxh64:<16 hex digits>" of the file's bytes
  int first_track = 0;   // its tracks are [first_track, first_track + track_count)
  int track_count = 0;
  int first_segment = 0;  // its segments are [first_segment, first_segment + segment_count)
  int segment_count = 0;
  std::int64_t frames = 0;
};

struct DatabaseIndex {
  std::string folder;
  // Every setting the build used, parsed once (fps, hop, pdf_epsilon, chroma_cqt, ...).
  DatabaseSettings typed_settings;
  // The same as the manifest stores it, for readers not yet on typed_settings and for printing.
  nlohmann::json settings;
  stats::Codebook codebook;
  std::vector<MusicRecord> music;
  std::vector<TrackRecord> tracks;
  std::vector<SegmentRecord> segments;
  // segments x clusters: label counts of each segment over its beat interval, frames
  // [first_frame, last_frame) (the shared last frame counts for the next segment), so the counts
  // of a segment sum to last_frame - first_frame.
  std::vector<float> segment_histograms;
  // FK joint positions (24 x 3, metres, y up) of each segment's first and last frame:
  // segments x 72 each. What the pose-alignment kernel needs without loading frames.
  std::vector<float> segment_first_joints;
  std::vector<float> segment_last_joints;
  std::vector<ShardRecord> shards;  // additive: the shard files, in order

  int clusters() const { return codebook.clusters; }
  const float* SegmentHistogram(int s) const {
    return segment_histograms.data() + std::size_t(s) * codebook.clusters;
  }
  const float* SegmentFirstJoints(int s) const {
    return segment_first_joints.data() + std::size_t(s) * 72;
  }
  const float* SegmentLastJoints(int s) const {
    return segment_last_joints.data() + std::size_t(s) * 72;
  }
};

// The per-frame data of one track.
struct TrackFrames {
  motion::Motion motion;              // root positions + 24 local rotations, at the database fps
  std::vector<float> joints;          // frame_count x 24 x 3, FK positions
  std::vector<std::uint16_t> labels;  // frame_count codebook labels
};

// Opens a database folder: reads and checks the manifest (schema version, checksums of every
// shard) and loads the index. Errors (kNotFound, kFormat, kSchemaMismatch) name the file.
DatabaseIndex ReadDatabaseIndex(const std::string& folder);

struct DatabaseOpenOptions {
  bool verify_checksums = true;  // hash every shard against the manifest (reads every byte)
};
// Additive: the same with options (e.g. a quick open that trusts sizes and schema versions).
DatabaseIndex ReadDatabaseIndex(const std::string& folder, const DatabaseOpenOptions& options);
// Loads one track's frames from its shard.
TrackFrames ReadTrackFrames(const DatabaseIndex& index, int track);

// What `choreo info DB --json` prints (and its text form shows): counts, hours of motion, mean
// segment length, codebook size, shards, tracks per genre and the build settings of the database
// read from `path`.
nlohmann::ordered_json DescribeDatabaseJson(const std::string& path, const DatabaseIndex& index);

}  // namespace choreo::storage
