#include "eval/music_match.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <exception>
#include <filesystem>
#include <set>

#include "core/error.h"
#include "storage/aist_layout.h"
#include "storage/audio_file.h"

namespace choreo::eval {

std::string MatchMusic(const MotionEntry& entry, const DanceProvenance* provenance,
                       const std::string& music_dir) {
  if (entry.database) return {};
  if (provenance && !provenance->song.empty()) {
    std::error_code ec;
    Require(std::filesystem::is_regular_file(provenance->song, ec), ErrorKind::kNotFound,
            entry.provenance + ": its song " + provenance->song + " does not exist");
    return provenance->song;
  }
  if (music_dir.empty()) return {};
  const std::string id = storage::aist::MusicId(entry.sequence);
  std::string found = id.empty() ? std::string() : storage::FindAudioFile(music_dir, id);
  if (found.empty()) found = storage::FindAudioFile(music_dir, entry.sequence);
  return found;
}

std::map<std::string, std::vector<int>> BeatsOfSongs(const std::vector<std::string>& songs,
                                                     ProgressSink& progress) {
  const std::set<std::string> unique(songs.begin(), songs.end());
  const std::vector<std::string> list(unique.begin(), unique.end());
  std::map<std::string, std::vector<int>> out;
  if (list.empty()) return out;
  std::vector<std::vector<int>> beats(list.size());
  std::vector<std::exception_ptr> errors(list.size());
  std::atomic<std::size_t> done{0};
  progress.Begin("analyse music", list.size());
  tbb::parallel_for(std::size_t(0), list.size(), [&](std::size_t i) {
    try {
      beats[i] = storage::AnalyzeAudioFile(list[i]).beat_frames;
    } catch (...) {
      errors[i] = std::current_exception();
    }
    progress.Advance(++done);
  });
  progress.End();
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
  for (std::size_t i = 0; i < list.size(); ++i) out[list[i]] = std::move(beats[i]);
  return out;
}

}  // namespace choreo::eval
