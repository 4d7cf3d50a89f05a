// `choreo info DB` for a dance database folder: tracks, music pieces, hours of motion, segments,
// clusters, shard sizes and the build settings (docs/indexer.md). info.cpp lists it among its
// describers.
#pragma once

#include <string>

namespace choreo::cli {

// True if `path` is a folder holding a database manifest.
bool IsDatabaseFolder(const std::string& path);
// Reads the database (checking every shard's checksum) and prints its description, or JSON.
void DescribeDatabase(const std::string& path, bool json);

}  // namespace choreo::cli
