// Reading a dance database: the manifest, then each shard's index tables (eagerly), and a track's
// frames on demand. Every check names the file it failed on.
#include "storage/dance_database.h"

#include <filesystem>
#include <map>

#include "core/error.h"
#include "storage/checksum.h"
#include "storage/database_schema.h"
#include "storage/file_util.h"
#include "storage/hdf5_file.h"

namespace choreo::storage {
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kJointValues = motion::kJointCount * 3;

std::vector<float> FloatsFrom(const nlohmann::json& array, std::size_t expected,
                              const std::string& what) {
  Require(array.is_array() && array.size() == expected, ErrorKind::kFormat,
          what + ": expected " + std::to_string(expected) + " numbers");
  std::vector<float> out;
  out.reserve(expected);
  for (const auto& v : array) out.push_back(static_cast<float>(v.get<double>()));
  return out;
}

stats::Codebook CodebookFrom(const nlohmann::json& j, const std::string& where) {
  stats::Codebook c;
  c.feature_dim = j.at("feature_dim").get<int>();
  c.pca_dim = j.at("pca_dim").get<int>();
  c.clusters = j.at("clusters").get<int>();
  Require(c.feature_dim > 0 && c.pca_dim > 0 && c.clusters > 0, ErrorKind::kFormat,
          where + ": codebook dimensions must be positive");
  const std::size_t fd = std::size_t(c.feature_dim), pd = std::size_t(c.pca_dim);
  c.feature_mean = FloatsFrom(j.at("feature_mean"), fd, where + ": codebook.feature_mean");
  c.feature_scale = FloatsFrom(j.at("feature_scale"), fd, where + ": codebook.feature_scale");
  c.components = FloatsFrom(j.at("components"), pd * fd, where + ": codebook.components");
  c.centroids =
      FloatsFrom(j.at("centroids"), std::size_t(c.clusters) * pd, where + ": codebook.centroids");
  try {
    c.Validate();
  } catch (const Error& e) {
    throw Error(ErrorKind::kFormat, where + ": " + e.what());
  }
  return c;
}

nlohmann::json ReadManifestJson(const std::string& path) {
  Require(fs::is_regular_file(path), ErrorKind::kNotFound,
          path +
              ": no manifest (not a choreo database, or its build has not finished; rerun "
              "`choreo index` to complete it)");
  const std::string text = ReadFile(path, std::uint64_t{1} << 30);
  // nlohmann's parser stops at a NUL byte as at the end of the text: whatever follows one would
  // be accepted unread.
  const std::size_t nul = text.find('\0');
  Require(nul == std::string::npos, ErrorKind::kFormat,
          path + ": not valid JSON: a NUL byte at offset " + std::to_string(nul) +
              " (a damaged manifest)");
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  Require(!j.is_discarded(), ErrorKind::kFormat, path + ": not valid JSON");
  Require(j.is_object(), ErrorKind::kFormat,
          path + ": the manifest must be a JSON object, not " + std::string(j.type_name()));
  // (Checked as a string first: `value()` throws on a "format" of another type.)
  Require(j.contains("format") && j["format"].is_string() &&
              j["format"].get<std::string>() == schema::kManifestFormat,
          ErrorKind::kFormat, path + ": not a choreo dance-database manifest");
  Require(j.contains("schema_version") && j["schema_version"].is_number_integer(),
          ErrorKind::kFormat, path + ": no schema_version");
  const int version = j["schema_version"].get<int>();
  Require(version == kDatabaseSchemaVersion, ErrorKind::kSchemaMismatch,
          path + ": schema version " + std::to_string(version) + ", this choreo reads version " +
              std::to_string(kDatabaseSchemaVersion) +
              " (rebuild the database with `choreo index`)");
  return j;
}

// Checks one shard file against its manifest entry and appends its index tables.
void LoadShard(const std::string& folder, int shard_index, const ShardRecord& record,
               const DatabaseOpenOptions& options, DatabaseIndex* index) {
  const std::string path = (fs::path(folder) / record.file).string();
  Require(fs::is_regular_file(path), ErrorKind::kNotFound,
          path + ": shard listed in the manifest is missing");
  const std::uint64_t bytes = fs::file_size(path);
  Require(bytes == record.bytes, ErrorKind::kSchemaMismatch,
          path + ": size " + std::to_string(bytes) + " bytes, the manifest says " +
              std::to_string(record.bytes) + " (damaged, or from another build)");
  if (options.verify_checksums) {
    const std::string checksum = FileChecksum(path);
    Require(checksum == record.checksum, ErrorKind::kSchemaMismatch,
            path + ": checksum mismatch (" + checksum + ", the manifest says " + record.checksum +
                "): the shard is damaged or from another build");
  }
  const H5File file = H5File::OpenReadOnly(path);
  Require(file.HasAttribute("/", schema::kAttrFormat) &&
              file.AttributeString("/", schema::kAttrFormat) == schema::kShardFormat,
          ErrorKind::kFormat, path + ": not a choreo database shard");
  const std::int64_t version = file.AttributeInt("/", schema::kAttrSchemaVersion);
  Require(version == kDatabaseSchemaVersion, ErrorKind::kSchemaMismatch,
          path + ": shard schema version " + std::to_string(version) + ", this choreo reads " +
              std::to_string(kDatabaseSchemaVersion));
  Require(file.AttributeInt("/", schema::kAttrFirstTrack) == record.first_track &&
              file.AttributeInt("/", schema::kAttrFirstSegment) == record.first_segment &&
              file.AttributeInt("/", schema::kAttrClusters) == index->codebook.clusters,
          ErrorKind::kFormat, path + ": does not match its manifest entry");

  const std::size_t k = std::size_t(index->codebook.clusters);
  const std::vector<std::string> names = file.ReadStrings(schema::kTrackName);
  const std::vector<std::string> sources = file.ReadStrings(schema::kTrackSource);
  const auto music = file.Read<std::int32_t>(schema::kTrackMusic);
  const auto frame_count = file.Read<std::int32_t>(schema::kTrackFrameCount);
  const auto first_segment = file.Read<std::int32_t>(schema::kTrackFirstSegment);
  const auto segment_count = file.Read<std::int32_t>(schema::kTrackSegmentCount);
  const auto beat_count = file.Read<std::int32_t>(schema::kTrackBeatCount);
  const auto beats = file.Read<std::int32_t>(schema::kTrackBeats);
  const std::size_t n = names.size();
  Require(n == std::size_t(record.track_count) && sources.size() == n && music.size() == n &&
              frame_count.size() == n && first_segment.size() == n && segment_count.size() == n &&
              beat_count.size() == n,
          ErrorKind::kFormat, path + ": track tables disagree with each other or the manifest");
  Require(int(index->tracks.size()) == record.first_track, ErrorKind::kFormat,
          path + ": tracks do not follow the previous shard's");
  std::size_t beat_at = 0;
  for (std::size_t i = 0; i < n; ++i) {
    TrackRecord t;
    t.name = names[i];
    t.source = sources[i];
    t.music = music[i];
    t.shard = shard_index;
    t.frame_count = frame_count[i];
    t.first_segment = first_segment[i];
    t.segment_count = segment_count[i];
    Require(beat_count[i] >= 0 && beat_at + std::size_t(beat_count[i]) <= beats.size(),
            ErrorKind::kFormat, path + ": beat table too short");
    t.beat_frames.assign(beats.begin() + beat_at, beats.begin() + beat_at + beat_count[i]);
    beat_at += std::size_t(beat_count[i]);
    Require(t.music >= 0 && t.music < int(index->music.size()), ErrorKind::kFormat,
            path + ": track " + t.name + " refers to music " + std::to_string(t.music) +
                ", which the manifest does not list");
    index->tracks.push_back(std::move(t));
  }

  const auto seg_track = file.Read<std::int32_t>(schema::kSegmentTrack);
  const auto seg_first = file.Read<std::int32_t>(schema::kSegmentFirstFrame);
  const auto seg_last = file.Read<std::int32_t>(schema::kSegmentLastFrame);
  const auto histograms = file.Read<float>(schema::kSegmentHistogram);
  const auto first_joints = file.Read<float>(schema::kSegmentFirstJoints);
  const auto last_joints = file.Read<float>(schema::kSegmentLastJoints);
  const std::size_t m = seg_track.size();
  Require(m == std::size_t(record.segment_count) && seg_first.size() == m && seg_last.size() == m &&
              histograms.size() == m * k && first_joints.size() == m * kJointValues &&
              last_joints.size() == m * kJointValues,
          ErrorKind::kFormat, path + ": segment tables disagree with each other or the manifest");
  Require(int(index->segments.size()) == record.first_segment, ErrorKind::kFormat,
          path + ": segments do not follow the previous shard's");
  for (std::size_t s = 0; s < m; ++s) {
    SegmentRecord seg{seg_track[s], seg_first[s], seg_last[s]};
    Require(seg.track >= record.first_track && seg.track < record.first_track + int(n) &&
                seg.first_frame >= 0 && seg.first_frame < seg.last_frame &&
                seg.last_frame < index->tracks[std::size_t(seg.track)].frame_count,
            ErrorKind::kFormat,
            path + ": segment " + std::to_string(record.first_segment + s) +
                " has an impossible frame range");
    index->segments.push_back(seg);
  }
  index->segment_histograms.insert(index->segment_histograms.end(), histograms.begin(),
                                   histograms.end());
  index->segment_first_joints.insert(index->segment_first_joints.end(), first_joints.begin(),
                                     first_joints.end());
  index->segment_last_joints.insert(index->segment_last_joints.end(), last_joints.begin(),
                                    last_joints.end());
}

}  // namespace

DatabaseIndex ReadDatabaseIndex(const std::string& folder) {
  return ReadDatabaseIndex(folder, DatabaseOpenOptions{});
}

DatabaseIndex ReadDatabaseIndex(const std::string& folder, const DatabaseOpenOptions& options) {
  Require(fs::is_directory(folder), ErrorKind::kNotFound, folder + ": no such database folder");
  const std::string manifest_path = (fs::path(folder) / schema::kManifestFile).string();
  const nlohmann::json j = ReadManifestJson(manifest_path);
  DatabaseIndex index;
  index.folder = folder;
  try {
    index.settings = j.at("settings");
    index.typed_settings = ParseDatabaseSettings(index.settings, manifest_path);
    index.codebook = CodebookFrom(j.at("codebook"), manifest_path);
    for (const auto& m : j.at("music")) {
      MusicRecord music;
      music.id = m.at("id").get<std::string>();
      music.genre = m.value("genre", std::string());
      music.source = m.value("source", std::string());
      music.frame_count = m.value("frame_count", 0);
      music.tempo_bpm = m.value("tempo_bpm", 0.0);
      music.pdf = FloatsFrom(m.at("pdf"), std::size_t(index.codebook.clusters),
                             manifest_path + ": music " + music.id + " pdf");
      music.tracks = m.at("tracks").get<std::vector<int>>();
      index.music.push_back(std::move(music));
    }
    for (const auto& s : j.at("shards")) {
      ShardRecord record;
      record.file = s.at("file").get<std::string>();
      Require(record.file.find('/') == std::string::npos && !record.file.empty(),
              ErrorKind::kFormat, manifest_path + ": bad shard file name " + record.file);
      record.bytes = s.at("bytes").get<std::uint64_t>();
      record.checksum = s.at("checksum").get<std::string>();
      record.first_track = s.at("first_track").get<int>();
      record.track_count = s.at("track_count").get<int>();
      record.first_segment = s.at("first_segment").get<int>();
      record.segment_count = s.at("segment_count").get<int>();
      record.frames = s.at("frames").get<std::int64_t>();
      index.shards.push_back(std::move(record));
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::kFormat, manifest_path + ": malformed manifest: " + e.what());
  }
  for (std::size_t s = 0; s < index.shards.size(); ++s) {
    LoadShard(folder, int(s), index.shards[s], options, &index);
  }
  for (const MusicRecord& m : index.music) {
    for (int t : m.tracks) {
      Require(t >= 0 && t < int(index.tracks.size()) &&
                  index.tracks[std::size_t(t)].music == int(&m - index.music.data()),
              ErrorKind::kFormat,
              manifest_path + ": music " + m.id + " lists a track that is not its own");
    }
  }
  return index;
}

TrackFrames ReadTrackFrames(const DatabaseIndex& index, int track) {
  Require(track >= 0 && track < int(index.tracks.size()), ErrorKind::kInvalidInput,
          index.folder + ": no track " + std::to_string(track));
  const TrackRecord& t = index.tracks[std::size_t(track)];
  Require(t.shard >= 0 && t.shard < int(index.shards.size()), ErrorKind::kInternal,
          index.folder + ": track " + t.name + " has no shard");
  const std::string path =
      (fs::path(index.folder) / index.shards[std::size_t(t.shard)].file).string();
  const H5File file = H5File::OpenReadOnly(path);
  const std::string group = schema::TrackFramesGroup(track) + "/";
  const auto root = file.Read<float>(group + schema::kFramesRoot);
  const auto rotation = file.Read<float>(group + schema::kFramesRotation);
  TrackFrames frames;
  frames.joints = file.Read<float>(group + schema::kFramesJoints);
  frames.labels = file.Read<std::uint16_t>(group + schema::kFramesLabels);
  const std::size_t f = std::size_t(t.frame_count);
  Require(root.size() == f * 3 && rotation.size() == f * motion::kJointCount * 4 &&
              frames.joints.size() == f * kJointValues && frames.labels.size() == f,
          ErrorKind::kFormat, path + ": frames of track " + t.name + " have the wrong size");
  frames.motion.fps = index.typed_settings.fps;
  frames.motion.Resize(t.frame_count);
  for (std::size_t i = 0; i < f; ++i) {
    frames.motion.root_positions[i] =
        Eigen::Vector3d(root[i * 3], root[i * 3 + 1], root[i * 3 + 2]);
    for (int j = 0; j < motion::kJointCount; ++j) {
      const float* q = rotation.data() + (i * motion::kJointCount + std::size_t(j)) * 4;
      // Stored as float: renormalise so the quaternion is unit to double precision.
      frames.motion.Rotation(int(i), j) = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
    }
  }
  return frames;
}

nlohmann::ordered_json DescribeDatabaseJson(const std::string& path, const DatabaseIndex& index) {
  const double fps = index.typed_settings.fps;
  long long frames = 0;
  for (const TrackRecord& t : index.tracks) frames += t.frame_count;
  std::uint64_t bytes = 0;
  for (const ShardRecord& s : index.shards) bytes += s.bytes;
  std::map<std::string, int> genres;  // genre -> tracks
  for (const MusicRecord& m : index.music)
    genres[m.genre.empty() ? "-" : m.genre] += int(m.tracks.size());
  double segment_frames = 0;
  for (const SegmentRecord& s : index.segments) segment_frames += s.last_frame - s.first_frame;
  nlohmann::ordered_json out;
  out["database"] = path;
  out["schema_version"] = kDatabaseSchemaVersion;
  out["tracks"] = index.tracks.size();
  out["music"] = index.music.size();
  out["frames"] = frames;
  out["motion_hours"] = frames / fps / 3600.0;
  out["segments"] = index.segments.size();
  out["mean_segment_s"] =
      index.segments.empty() ? 0.0 : segment_frames / index.segments.size() / fps;
  out["clusters"] = index.codebook.clusters;
  out["pca_dim"] = index.codebook.pca_dim;
  out["bytes"] = bytes;
  nlohmann::ordered_json shards = nlohmann::ordered_json::array();
  for (const ShardRecord& s : index.shards) {
    shards.push_back({{"file", s.file},
                      {"bytes", s.bytes},
                      {"tracks", s.track_count},
                      {"segments", s.segment_count},
                      {"frames", s.frames},
                      {"checksum", s.checksum}});
  }
  out["shards"] = shards;
  out["genres"] = genres;
  out["settings"] = index.settings;
  return out;
}

}  // namespace choreo::storage
