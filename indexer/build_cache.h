// The pass-1 cache of a build, kept in DB/.cache so that a rerun (after a crash, a kill, or to
// add shards) does not decode, analyse or parse again what it already did:
// - files/:  each source file's content checksum, trusted while its size and mtime are unchanged;
// - music/:  each music file's analysis (features, beats, tempo), by content and settings;
// - motion/: each motion file's frame count and rate, by content.
// Every entry is written atomically and carries a checksum of its content; a damaged or
// unreadable entry is recomputed (with a note), never trusted. The cache is an optimisation:
// when it cannot be written (DB/.cache is a file, the disk is full) the build goes on without it,
// after one warning.
#pragma once

#include <atomic>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/audio/music_features.h"
#include "core/error.h"

namespace choreo::indexer {

struct MotionSummary {
  int frames = 0;
  double fps = 0.0;
};

class BuildCache {
 public:
  // `enabled` false: nothing is read or written (every call computes).
  BuildCache(std::string folder, bool enabled);

  const std::string& folder() const { return folder_; }
  bool enabled() const { return enabled_; }

  // "xxh64:..." of the file's bytes.
  std::string FileChecksum(const std::string& path) const;

  std::optional<audio::MusicFeatures> LoadMusic(const std::string& key) const;
  void StoreMusic(const std::string& key, const audio::MusicFeatures& features) const;

  std::optional<MotionSummary> LoadMotion(const std::string& key) const;
  void StoreMotion(const std::string& key, const MotionSummary& summary) const;

 private:
  std::string Entry(const std::string& kind, const std::string& key, const char* extension) const;

  void WriteJsonEntry(const std::string& entry, nlohmann::json j) const;
  // The first failed write warns and turns writing off for the rest of the build.
  void StopWriting(const Error& e) const;

  std::string folder_;
  bool enabled_;
  mutable std::atomic<bool> writable_{true};
};

}  // namespace choreo::indexer
