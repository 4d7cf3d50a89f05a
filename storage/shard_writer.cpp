#include "storage/shard_writer.h"

#include <filesystem>

#include "core/error.h"
#include "core/log.h"
#include "core/motion/skeleton.h"
#include "storage/checksum.h"
#include "storage/database_schema.h"
#include "storage/file_util.h"

namespace choreo::storage {
namespace fs = std::filesystem;

namespace schema {

std::string ShardFileName(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "shard-%05d.h5", index);
  return name;
}

std::string BuildRecordPath(const std::string& folder, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "shard-%05d.json", index);
  return (fs::path(folder) / kBuildRecordsFolder / name).string();
}

std::string TrackFramesGroup(int track) {
  char name[32];
  std::snprintf(name, sizeof name, "/frames/%06d", track);
  return name;
}

}  // namespace schema

namespace {

constexpr std::uint64_t kJointValues = motion::kJointCount * 3;

void CheckTrack(const ShardTrack& t, int clusters, const std::string& where) {
  const std::size_t frames = static_cast<std::size_t>(t.record.frame_count);
  const std::size_t segments = static_cast<std::size_t>(t.record.segment_count);
  const bool ok = t.root_positions.size() == frames * 3 &&
                  t.rotations.size() == frames * motion::kJointCount * 4 &&
                  t.joints.size() == frames * kJointValues && t.labels.size() == frames &&
                  t.pdf.size() == std::size_t(clusters) && t.segments.size() == segments &&
                  t.histograms.size() == segments * std::size_t(clusters) &&
                  t.first_joints.size() == segments * kJointValues &&
                  t.last_joints.size() == segments * kJointValues;
  Require(ok, ErrorKind::kInternal, where + ": inconsistent sizes for track " + t.record.name);
}

}  // namespace

ShardRecord WriteShard(const std::string& folder, const ShardContent& content,
                       const ShardWriteOptions& options) {
  const std::string path = (fs::path(folder) / schema::ShardFileName(content.index)).string();
  Require(!content.tracks.empty(), ErrorKind::kInternal, path + ": a shard needs tracks");
  const std::uint64_t k = static_cast<std::uint64_t>(content.clusters);

  // Gather the per-track and per-segment tables.
  std::vector<std::string> names, sources;
  std::vector<std::int32_t> music, frame_count, first_segment, segment_count, beat_count, beats;
  std::vector<std::int32_t> seg_track, seg_first, seg_last;
  std::vector<float> pdf, histograms, first_joints, last_joints;
  std::int64_t frames = 0;
  int next_segment = content.first_segment;
  for (const ShardTrack& t : content.tracks) {
    CheckTrack(t, content.clusters, path);
    Require(t.record.first_segment == next_segment, ErrorKind::kInternal,
            path + ": segments of " + t.record.name + " are not contiguous");
    next_segment += t.record.segment_count;
    names.push_back(t.record.name);
    sources.push_back(t.record.source);
    music.push_back(t.record.music);
    frame_count.push_back(t.record.frame_count);
    first_segment.push_back(t.record.first_segment);
    segment_count.push_back(t.record.segment_count);
    beat_count.push_back(static_cast<std::int32_t>(t.record.beat_frames.size()));
    beats.insert(beats.end(), t.record.beat_frames.begin(), t.record.beat_frames.end());
    pdf.insert(pdf.end(), t.pdf.begin(), t.pdf.end());
    for (const SegmentRecord& s : t.segments) {
      seg_track.push_back(s.track);
      seg_first.push_back(s.first_frame);
      seg_last.push_back(s.last_frame);
    }
    histograms.insert(histograms.end(), t.histograms.begin(), t.histograms.end());
    first_joints.insert(first_joints.end(), t.first_joints.begin(), t.first_joints.end());
    last_joints.insert(last_joints.end(), t.last_joints.begin(), t.last_joints.end());
    frames += t.record.frame_count;
  }
  const std::uint64_t n = names.size(), m = seg_track.size();

  EnsureParentFolder(path);
  TemporaryFile temporary(path, TemporaryFile::Open::kNameOnly);
  {
    H5File file = H5File::Create(temporary.path(), path);
    file.SetAttribute("/", schema::kAttrFormat, schema::kShardFormat);
    file.SetAttribute("/", schema::kAttrSchemaVersion, std::int64_t{kDatabaseSchemaVersion});
    file.SetAttribute("/", schema::kAttrShardIndex, std::int64_t{content.index});
    file.SetAttribute("/", schema::kAttrBuildKey, content.build_key);
    file.SetAttribute("/", schema::kAttrFirstTrack, std::int64_t{content.first_track});
    file.SetAttribute("/", schema::kAttrFirstSegment, std::int64_t{content.first_segment});
    file.SetAttribute("/", schema::kAttrClusters, std::int64_t{content.clusters});
    file.SetAttribute("/", schema::kAttrFps, content.fps);

    file.WriteStrings(schema::kTrackName, names);
    file.WriteStrings(schema::kTrackSource, sources);
    file.Write(schema::kTrackMusic, music);
    file.Write(schema::kTrackFrameCount, frame_count);
    file.Write(schema::kTrackFirstSegment, first_segment);
    file.Write(schema::kTrackSegmentCount, segment_count);
    file.Write(schema::kTrackBeatCount, beat_count);
    file.Write(schema::kTrackBeats, beats);
    file.Write(schema::kTrackPdf, pdf, Dims{n, k});

    file.Write(schema::kSegmentTrack, seg_track);
    file.Write(schema::kSegmentFirstFrame, seg_first);
    file.Write(schema::kSegmentLastFrame, seg_last);
    file.Write(schema::kSegmentHistogram, histograms, Dims{m, k});
    file.Write(schema::kSegmentFirstJoints, first_joints, Dims{m, motion::kJointCount, 3});
    file.Write(schema::kSegmentLastJoints, last_joints, Dims{m, motion::kJointCount, 3});

    DatasetOptions frame_options;
    frame_options.gzip_level = options.gzip_level;
    for (std::size_t i = 0; i < content.tracks.size(); ++i) {
      const ShardTrack& t = content.tracks[i];
      const std::string group = schema::TrackFramesGroup(content.first_track + int(i)) + "/";
      const std::uint64_t f = static_cast<std::uint64_t>(t.record.frame_count);
      file.Write(group + schema::kFramesRoot, t.root_positions, Dims{f, 3}, frame_options);
      file.Write(group + schema::kFramesRotation, t.rotations, Dims{f, motion::kJointCount, 4},
                 frame_options);
      file.Write(group + schema::kFramesJoints, t.joints, Dims{f, motion::kJointCount, 3},
                 frame_options);
      file.Write(group + schema::kFramesLabels, t.labels, Dims{f}, frame_options);
    }
    file.Close();
  }

  ShardRecord record;
  record.file = schema::ShardFileName(content.index);
  record.bytes = fs::file_size(temporary.path());
  record.checksum = FileChecksum(temporary.path());
  record.first_track = content.first_track;
  record.track_count = static_cast<int>(n);
  record.first_segment = content.first_segment;
  record.segment_count = static_cast<int>(m);
  record.frames = frames;
  temporary.Commit();
  WriteFileAtomically(schema::BuildRecordPath(folder, content.index),
                      nlohmann::json({{"file", record.file},
                                      {"bytes", record.bytes},
                                      {"checksum", record.checksum},
                                      {"build_key", content.build_key}})
                              .dump(1) +
                          "\n");
  return record;
}

namespace {

// The size and checksum the shard's build recorded, if the record exists and is for `build_key`.
std::optional<std::pair<std::uint64_t, std::string>> RecordedChecksum(
    const std::string& folder, int index, const std::string& build_key) {
  const std::string path = schema::BuildRecordPath(folder, index);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(ReadFile(path, 1 << 16));
    if (j.at("file") != schema::ShardFileName(index) || j.at("build_key") != build_key) {
      return std::nullopt;
    }
    return std::make_pair(j.at("bytes").get<std::uint64_t>(), j.at("checksum").get<std::string>());
  } catch (const std::exception&) {
    return std::nullopt;  // a damaged record: the shard is rebuilt
  }
}

}  // namespace

std::optional<ShardRecord> FinishedShard(const std::string& folder, int index,
                                         const std::string& build_key) {
  const std::string path = (fs::path(folder) / schema::ShardFileName(index)).string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  const auto recorded = RecordedChecksum(folder, index, build_key);
  if (!recorded) return std::nullopt;  // not written by this build (or its record is lost)
  try {
    const std::uint64_t bytes = fs::file_size(path);
    const std::string checksum = FileChecksum(path);
    if (bytes != recorded->first || checksum != recorded->second) {
      log::Warn(path + ": damaged (" + std::to_string(bytes) + " bytes, " + checksum +
                "; its build recorded " + std::to_string(recorded->first) + " bytes, " +
                recorded->second + "): rebuilding it");
      return std::nullopt;
    }
    const H5File file = H5File::OpenReadOnly(path);
    if (file.AttributeString("/", schema::kAttrFormat) != schema::kShardFormat ||
        file.AttributeInt("/", schema::kAttrSchemaVersion) != kDatabaseSchemaVersion ||
        file.AttributeInt("/", schema::kAttrShardIndex) != index ||
        file.AttributeString("/", schema::kAttrBuildKey) != build_key) {
      return std::nullopt;
    }
    ShardRecord record;
    record.file = schema::ShardFileName(index);
    record.first_track = static_cast<int>(file.AttributeInt("/", schema::kAttrFirstTrack));
    record.first_segment = static_cast<int>(file.AttributeInt("/", schema::kAttrFirstSegment));
    record.track_count = static_cast<int>(file.Shape(schema::kTrackName).at(0));
    record.segment_count = static_cast<int>(file.Shape(schema::kSegmentTrack).at(0));
    for (std::int32_t f : file.Read<std::int32_t>(schema::kTrackFrameCount)) record.frames += f;
    record.bytes = bytes;
    record.checksum = checksum;
    return record;
  } catch (const Error&) {
    return std::nullopt;  // unreadable: rebuild it
  }
}

namespace {

nlohmann::json FloatArray(const std::vector<float>& values) {
  nlohmann::json array = nlohmann::json::array();
  for (float v : values) array.push_back(static_cast<double>(v));
  return array;
}

}  // namespace

void WriteManifest(const std::string& folder, const ManifestContent& manifest) {
  manifest.codebook.Validate();
  nlohmann::json j;
  j["format"] = schema::kManifestFormat;
  j["schema_version"] = kDatabaseSchemaVersion;
  j["settings"] = DatabaseSettingsJson(manifest.settings);
  const stats::Codebook& c = manifest.codebook;
  j["codebook"] = {{"feature_dim", c.feature_dim},
                   {"pca_dim", c.pca_dim},
                   {"clusters", c.clusters},
                   {"feature_mean", FloatArray(c.feature_mean)},
                   {"feature_scale", FloatArray(c.feature_scale)},
                   {"components", FloatArray(c.components)},
                   {"centroids", FloatArray(c.centroids)}};
  nlohmann::json music = nlohmann::json::array();
  for (const MusicRecord& m : manifest.music) {
    music.push_back({{"id", m.id},
                     {"genre", m.genre},
                     {"source", m.source},
                     {"frame_count", m.frame_count},
                     {"tempo_bpm", m.tempo_bpm},
                     {"pdf", FloatArray(m.pdf)},
                     {"tracks", m.tracks}});
  }
  j["music"] = music;
  nlohmann::json shards = nlohmann::json::array();
  std::int64_t frames = 0;
  int tracks = 0, segments = 0;
  for (const ShardRecord& s : manifest.shards) {
    shards.push_back({{"file", s.file},
                      {"bytes", s.bytes},
                      {"checksum", s.checksum},
                      {"first_track", s.first_track},
                      {"track_count", s.track_count},
                      {"first_segment", s.first_segment},
                      {"segment_count", s.segment_count},
                      {"frames", s.frames}});
    frames += s.frames;
    tracks += s.track_count;
    segments += s.segment_count;
  }
  j["shards"] = shards;
  j["totals"] = {{"tracks", tracks},
                 {"music", manifest.music.size()},
                 {"segments", segments},
                 {"frames", frames}};
  WriteFileAtomically((fs::path(folder) / schema::kManifestFile).string(), j.dump(1) + "\n");
}

}  // namespace choreo::storage
