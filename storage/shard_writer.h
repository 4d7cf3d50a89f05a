// Writing a dance database: one shard file at a time (under a temporary name, renamed when
// complete), and the manifest last. Only the indexer's single writer stage calls these, so HDF5
// is never written from two threads at once.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "storage/dance_database.h"
#include "storage/hdf5_file.h"

namespace choreo::storage {

// Everything a shard stores about one track. Segment frame numbers are track-local.
struct ShardTrack {
  TrackRecord record;                   // first_segment is the global index of its first segment
  std::vector<float> root_positions;    // frame_count x 3
  std::vector<float> rotations;         // frame_count x 24 x 4, (w, x, y, z)
  std::vector<float> joints;            // frame_count x 24 x 3
  std::vector<std::uint16_t> labels;    // frame_count
  std::vector<float> pdf;               // clusters: the track's own smoothed label PDF
  std::vector<SegmentRecord> segments;  // record.segment_count, track field = global track index
  std::vector<float> histograms;        // segments x clusters
  std::vector<float> first_joints;      // segments x 72
  std::vector<float> last_joints;       // segments x 72
};

struct ShardContent {
  int index = 0;
  int first_track = 0;    // global index of tracks[0]
  int first_segment = 0;  // global index of the first segment of tracks[0]
  int clusters = 0;
  double fps = 60.0;
  // A digest of everything the shard's content depends on; a resumed build keeps a finished
  // shard only if its key matches.
  std::string build_key;
  std::vector<ShardTrack> tracks;
};

struct ShardWriteOptions {
  int gzip_level = 0;  // 0 = uncompressed; 1..9 = deflate + shuffle on the per-frame datasets
};

// Writes folder/shard-NNNNN.h5 atomically, then its build record (schema::BuildRecordPath), and
// returns its manifest entry (size, checksum).
ShardRecord WriteShard(const std::string& folder, const ShardContent& content,
                       const ShardWriteOptions& options = {});

// The manifest entry of folder/shard-NNNNN.h5 if it exists, still has the size and checksum its
// build recorded for `build_key`, opens, and carries `build_key` and this schema version; nothing
// otherwise (it must be rebuilt; a shard that differs from its record is reported as damaged).
std::optional<ShardRecord> FinishedShard(const std::string& folder, int index,
                                         const std::string& build_key);

struct ManifestContent {
  DatabaseSettings settings;
  stats::Codebook codebook;
  std::vector<MusicRecord> music;
  std::vector<ShardRecord> shards;
};

// Writes folder/manifest.json atomically. Call it after every shard is complete.
void WriteManifest(const std::string& folder, const ManifestContent& manifest);

}  // namespace choreo::storage
