#include "cli/commands/info_database.h"

#include <cstdio>
#include <filesystem>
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
  const nlohmann::ordered_json d = storage::DescribeDatabaseJson(path, index);
  if (json) {
    std::printf("%s\n", d.dump(2).c_str());
    return;
  }
  std::printf("%s: choreo dance database (schema %d, built by choreo %s)\n", path.c_str(),
              storage::kDatabaseSchemaVersion,
              index.typed_settings.choreo_version.empty()
                  ? "?"
                  : index.typed_settings.choreo_version.c_str());
  std::printf("  tracks        %zu (%.2f h of motion, %lld frames at %g fps)\n",
              index.tracks.size(), d["motion_hours"].get<double>(), d["frames"].get<long long>(),
              index.typed_settings.fps);
  std::printf("  music pieces  %zu", index.music.size());
  const char* separator = " (tracks per genre: ";
  for (const auto& [genre, tracks] : d["genres"].items()) {
    std::printf("%s%s %d", separator, genre.c_str(), tracks.get<int>());
    separator = ", ";
  }
  std::printf("%s\n", d["genres"].empty() ? "" : ")");
  std::printf("  segments      %zu (beat to beat, mean %.3f s)\n", index.segments.size(),
              d["mean_segment_s"].get<double>());
  std::printf("  codebook      %d clusters, PCA %d of %d features, seed %llu\n",
              index.codebook.clusters, index.codebook.pca_dim, index.codebook.feature_dim,
              static_cast<unsigned long long>(index.typed_settings.codebook.seed));
  std::printf("  shards        %zu, %.1f MB (checksums verified)\n", index.shards.size(),
              d["bytes"].get<std::uint64_t>() / 1048576.0);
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
