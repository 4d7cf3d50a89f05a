// The database folder while a build runs: created if missing, refused if it holds something
// other than a choreo database, locked against a second concurrent build (flock, released even
// when the process is killed), and cleared of temporaries an interrupted build left behind.
#pragma once

#include <string>

namespace choreo::indexer {

class OutputFolder {
 public:
  explicit OutputFolder(std::string path);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::string& path() const { return path_; }
  std::string CacheFolder() const { return CacheFolderOf(path_); }
  static std::string CacheFolderOf(const std::string& database_folder);
  // The database is about to change: a reader must not see the old manifest with new shards.
  void RemoveManifest() const;
  // Removes shard files numbered `count` and up (left by an earlier build of more shards).
  void RemoveShardsFrom(int count) const;

 private:
  std::string path_;
  int lock_fd_ = -1;
};

}  // namespace choreo::indexer
