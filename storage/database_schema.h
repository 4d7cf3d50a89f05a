// The on-disk layout of a dance database (schema kDatabaseSchemaVersion), shared by the shard
// writer and the reader so that both name every file and dataset the same way. docs/indexer.md
// describes each dataset.
#pragma once

#include <string>

namespace choreo::storage::schema {

inline constexpr const char* kManifestFile = "manifest.json";
inline constexpr const char* kManifestFormat = "choreo-dance-database";
inline constexpr const char* kShardFormat = "choreo-dance-database-shard";

// shard-00000.h5, shard-00001.h5, ...
std::string ShardFileName(int index);
// What each shard's build recorded when it wrote the shard (its size, checksum and build key):
// .build/shard-00000.json, ... A rerun keeps a shard only when it still matches its record.
inline constexpr const char* kBuildRecordsFolder = ".build";
std::string BuildRecordPath(const std::string& folder, int index);
// The group holding one track's frames: /frames/000042 (global track index, six digits or more).
std::string TrackFramesGroup(int track);

// Root attributes of a shard.
inline constexpr const char* kAttrFormat = "format";
inline constexpr const char* kAttrSchemaVersion = "schema_version";
inline constexpr const char* kAttrShardIndex = "shard";
inline constexpr const char* kAttrBuildKey = "build_key";
inline constexpr const char* kAttrFirstTrack = "first_track";
inline constexpr const char* kAttrFirstSegment = "first_segment";
inline constexpr const char* kAttrClusters = "clusters";
inline constexpr const char* kAttrFps = "fps";

// Per-track datasets (one row per track of the shard).
inline constexpr const char* kTrackName = "/tracks/name";
inline constexpr const char* kTrackSource = "/tracks/source";
inline constexpr const char* kTrackMusic = "/tracks/music";
inline constexpr const char* kTrackFrameCount = "/tracks/frame_count";
inline constexpr const char* kTrackFirstSegment = "/tracks/first_segment";
inline constexpr const char* kTrackSegmentCount = "/tracks/segment_count";
inline constexpr const char* kTrackBeatCount = "/tracks/beat_count";
inline constexpr const char* kTrackBeats = "/tracks/beats";  // all tracks' beats, concatenated
inline constexpr const char* kTrackPdf = "/tracks/pdf";      // tracks x clusters

// Per-segment datasets (one row per segment of the shard).
inline constexpr const char* kSegmentTrack = "/segments/track";
inline constexpr const char* kSegmentFirstFrame = "/segments/first_frame";
inline constexpr const char* kSegmentLastFrame = "/segments/last_frame";
inline constexpr const char* kSegmentHistogram = "/segments/histogram";       // x clusters
inline constexpr const char* kSegmentFirstJoints = "/segments/first_joints";  // x 24 x 3
inline constexpr const char* kSegmentLastJoints = "/segments/last_joints";    // x 24 x 3

// Datasets inside a track's frames group.
inline constexpr const char* kFramesRoot = "root_position";  // frames x 3
inline constexpr const char* kFramesRotation = "rotation";   // frames x 24 x 4, (w, x, y, z)
inline constexpr const char* kFramesJoints = "joints";       // frames x 24 x 3, FK positions
inline constexpr const char* kFramesLabels = "labels";       // frames, uint16

}  // namespace choreo::storage::schema
