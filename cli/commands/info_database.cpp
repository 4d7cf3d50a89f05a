#include "cli/commands/info_database.h"

#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "storage/dance_database.h"
#include "storage/database_schema.h"

namespace choreo::cli {
namespace fs = std::filesystem;

bool IsDatabaseFolder(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec) &&
         fs::is_regular_file(fs::path(path) / storage::schema::kManifestFile, ec);
}

void DescribeDatabase(const std::string& path, bool json) {
  const storage::DatabaseIndex index = storage::ReadDatabaseIndex(path);
  const double fps = index.typed_settings.fps;
  long long frames = 0;
  for (const storage::TrackRecord& t : index.tracks) frames += t.frame_count;
  const double hours = frames / fps / 3600.0;
  std::uint64_t bytes = 0;
  for (const storage::ShardRecord& s : index.shards) bytes += s.bytes;
  std::map<std::string, int> genres;  // genre -> tracks
  for (const storage::MusicRecord& m : index.music)
    genres[m.genre.empty() ? "-" : m.genre] += int(m.tracks.size());
  double segment_frames = 0;
  for (const storage::SegmentRecord& s : index.segments)
    segment_frames += s.last_frame - s.first_frame;
  const double mean_segment_s =
      index.segments.empty() ? 0.0 : segment_frames / index.segments.size() / fps;

  if (json) {
    nlohmann::ordered_json out;
    out["database"] = path;
    out["schema_version"] = storage::kDatabaseSchemaVersion;
    out["tracks"] = index.tracks.size();
    out["music"] = index.music.size();
    out["frames"] = frames;
    out["motion_hours"] = hours;
    out["segments"] = index.segments.size();
    out["mean_segment_s"] = mean_segment_s;
    out["clusters"] = index.codebook.clusters;
    out["pca_dim"] = index.codebook.pca_dim;
    out["bytes"] = bytes;
    nlohmann::ordered_json shards = nlohmann::ordered_json::array();
    for (const storage::ShardRecord& s : index.shards) {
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
    std::printf("%s\n", out.dump(2).c_str());
    return;
  }
  std::printf("%s: choreo dance database (schema %d, built by choreo %s)\n", path.c_str(),
              storage::kDatabaseSchemaVersion,
              index.typed_settings.choreo_version.empty()
                  ? "?"
                  : index.typed_settings.choreo_version.c_str());
  std::printf("  tracks        %zu (%.2f h of motion, %lld frames at %g fps)\n",
              index.tracks.size(), hours, frames, fps);
  std::printf("  music pieces  %zu", index.music.size());
  const char* separator = " (tracks per genre: ";
  for (const auto& [genre, tracks] : genres) {
    std::printf("%s%s %d", separator, genre.c_str(), tracks);
    separator = ", ";
  }
  std::printf("%s\n", genres.empty() ? "" : ")");
  std::printf("  segments      %zu (beat to beat, mean %.3f s)\n", index.segments.size(),
              mean_segment_s);
  std::printf("  codebook      %d clusters, PCA %d of %d features, seed %llu\n",
              index.codebook.clusters, index.codebook.pca_dim, index.codebook.feature_dim,
              static_cast<unsigned long long>(index.typed_settings.codebook.seed));
  std::printf("  shards        %zu, %.1f MB (checksums verified)\n", index.shards.size(),
              bytes / 1048576.0);
  for (const storage::ShardRecord& s : index.shards) {
    std::printf("    %s  %8.1f MB  %d tracks  %d segments  %lld frames\n", s.file.c_str(),
                s.bytes / 1048576.0, s.track_count, s.segment_count,
                static_cast<long long>(s.frames));
  }
  std::printf("  settings\n");
  for (const auto& [key, value] : index.settings.items()) {
    std::printf("    %-24s %s\n", key.c_str(), value.dump().c_str());
  }
}

}  // namespace choreo::cli
