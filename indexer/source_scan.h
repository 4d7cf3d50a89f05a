// Pass 1 of a build, one job per source file: analyse a music file, or read a motion file. Each
// job is independent (the builder runs them in parallel) and reports trouble as a Problem rather
// than throwing, so that one bad file never stops the rest of the corpus.
#pragma once

#include <string>

#include "core/audio/analysis.h"
#include "indexer/build_cache.h"
#include "indexer/corpus.h"

namespace choreo::indexer {

struct MusicScan {
  bool ok = false;
  bool cached = false;
  std::string checksum;  // of the file's bytes
  audio::MusicFeatures features;
  Problem problem;  // when !ok
};

// Analyses (or loads from the cache) one music file. Fewer than two beats is a problem: no
// segment could be cut from any dance to it.
MusicScan ScanMusic(const MusicSource& music, const audio::AnalysisSettings& analysis,
                    const BuildCache& cache);

struct MotionScan {
  bool ok = false;
  bool cached = false;
  std::string checksum;
  MotionSummary summary;
  Problem problem;
};

// Reads (or recalls from the cache) one motion file's length, checking it is at `fps`.
MotionScan ScanMotion(const TrackSource& track, double fps, const BuildCache& cache);

// The cache key of an analysis: the file's content and every setting the features depend on.
std::string MusicAnalysisKey(const std::string& checksum, const audio::AnalysisSettings& analysis);

}  // namespace choreo::indexer
