#include "indexer/source_scan.h"

#include <cmath>

#include "choreo/build_info.h"
#include "core/error.h"
#include "indexer/motion_source.h"
#include "storage/audio_file.h"

namespace choreo::indexer {

std::string MusicAnalysisKey(const std::string& checksum, const audio::AnalysisSettings& analysis) {
  char settings[128];
  std::snprintf(settings, sizeof settings, "|fps=%.17g|start_bpm=%.17g|cqt=%s|", analysis.fps,
                analysis.start_bpm, audio::CqtAlgorithmName(analysis.cqt));
  return "music-analysis|" + checksum + settings + "choreo-" CHOREO_VERSION_STRING;
}

MusicScan ScanMusic(const MusicSource& music, const audio::AnalysisSettings& analysis,
                    const BuildCache& cache) {
  MusicScan scan;
  try {
    scan.checksum = cache.FileChecksum(music.path);
    const std::string key = MusicAnalysisKey(scan.checksum, analysis);
    if (auto cached = cache.LoadMusic(key)) {
      scan.features = std::move(*cached);
      scan.cached = true;
    } else {
      scan.features = storage::AnalyzeAudioFile(music.path, analysis);
      cache.StoreMusic(key, scan.features);
    }
  } catch (const Error& e) {
    scan.problem = {music.display, std::string("cannot analyse: ") + e.what()};
    return scan;
  }
  if (scan.features.beat_frames.size() < 2) {
    scan.problem = {music.display, "silent or beatless audio (" +
                                       std::to_string(scan.features.beat_frames.size()) +
                                       " beats): no segment can be cut to it"};
    return scan;
  }
  scan.ok = true;
  return scan;
}

MotionScan ScanMotion(const TrackSource& track, double fps, const BuildCache& cache) {
  MotionScan scan;
  try {
    scan.checksum = cache.FileChecksum(track.path);
    char suffix[48];
    std::snprintf(suffix, sizeof suffix, "|assumed_fps=%.17g", fps);
    const std::string key = "motion|" + scan.checksum + suffix;
    if (auto cached = cache.LoadMotion(key)) {
      scan.summary = *cached;
      scan.cached = true;
    } else {
      const MotionInfo info = ProbeMotionFile(track.path, fps);
      scan.summary = {info.frames, info.fps};
      cache.StoreMotion(key, scan.summary);
    }
  } catch (const Error& e) {
    scan.problem = {track.display, std::string("cannot read: ") + e.what()};
    return scan;
  }
  if (std::abs(scan.summary.fps - fps) > 1e-6) {
    char text[128];
    std::snprintf(text, sizeof text,
                  "motion at %g fps, the database is at %g fps; resample it first",
                  scan.summary.fps, fps);
    scan.problem = {track.display, text};
    return scan;
  }
  if (scan.summary.frames < 2) {
    scan.problem = {track.display, "motion of " + std::to_string(scan.summary.frames) + " frames"};
    return scan;
  }
  scan.ok = true;
  return scan;
}

}  // namespace choreo::indexer
