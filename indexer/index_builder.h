// The parallel two-pass build of a dance database (docs/architecture.md), `choreo index`.
//   pass 1 (parallel over files): analyse each distinct music file once, read each motion, align
//          them (60 fps both; trimmed to the shorter), cached per file in DB/.cache;
//   codebook: z-score, PCA, k-means on the frames of every indexed music piece (or a sample);
//   pass 2 (parallel over tracks): labels, beat-to-beat segments and their label histograms,
//          music and track PDFs, FK joint positions; shards written in order by one writer.
// Resumable: a finished shard whose build key matches is kept; the manifest is written last.
#pragma once

#include <cstdint>
#include <string>

#include "core/audio/analysis.h"
#include "core/progress.h"
#include "core/stats/codebook.h"
#include "indexer/corpus.h"
#include "indexer/problems.h"
#include "storage/database_settings.h"

namespace choreo::indexer {

struct IndexSettings {
  CorpusOptions corpus;
  std::string output;                // the database folder
  stats::CodebookSettings codebook;  // D, K, seed, Lloyd iterations, sample limit
  // Added to every label count before normalising, > 0.
  double pdf_epsilon = storage::kDefaultPdfEpsilon;
  bool aist_tempo_hints = false;  // start BPM from the AIST++ music id (REFERENCE.md 5)
  audio::CqtAlgorithm cqt = audio::CqtAlgorithm::kFullRate;  // for chroma CENS
  std::int64_t shard_frames = 1 << 18;  // frames per shard (a shard holds at least one track)
  int gzip_level = 0;                   // 0..9 on the per-frame datasets
  bool strict = false;                  // any corpus problem is fatal
  bool use_cache = true;                // DB/.cache for pass 1
};

struct IndexSummary {
  std::string layout;
  int tracks = 0;
  int music = 0;
  int segments = 0;
  std::int64_t frames = 0;
  double motion_hours = 0.0;
  int shards = 0;
  int shards_reused = 0;  // kept from an earlier, interrupted build
  std::uint64_t database_bytes = 0;
  int music_analysed = 0, music_cached = 0;
  int motions_read = 0, motions_cached = 0;
  int trimmed = 0;  // tracks whose music and motion lengths differ by more than a second
  int ignored = 0, outside_split = 0;
  stats::CodebookFitReport fit;
  double pass1_seconds = 0.0, codebook_seconds = 0.0, pass2_seconds = 0.0;  // wall
  // CPU seconds of the whole process (all threads) in each phase: what the machine's load does
  // not distort.
  double pass1_cpu = 0.0, codebook_cpu = 0.0, pass2_cpu = 0.0;
  Problems problems;
};

// Builds (or finishes) the database `settings.output`. Throws Error for an empty result, for any
// problem under `strict`, for unusable settings, and when the output folder is not a database.
IndexSummary BuildDatabase(const IndexSettings& settings, ProgressSink& progress);

}  // namespace choreo::indexer
