// Batch generation (`choreo batch`): one dance per song for many songs, TBB over the songs with
// the DP's own parallelism nested inside. A song that fails is reported and the rest go on; a
// rerun skips songs whose output and provenance already exist with the same settings; a JSON
// summary gives every song's status and phase timings.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/progress.h"
#include "search/generator.h"

namespace choreo::search {

struct BatchJob {
  std::string song;
  std::string output;  // OUTDIR/<song stem>.<format>
};

// Writes the HTML preview of `generation`, the dance of `job` (already written to job.output), at
// `html_path`. The CLI gives cli/generation_preview's writer: search does not link preview/.
using PreviewWriter = std::function<void(const std::string& html_path, const BatchJob& job,
                                         const Generation& generation)>;

struct BatchSettings {
  GenerateSettings generate;
  bool skip_finished = true;
  PreviewWriter
      write_preview;      // when set, each dance's HTML preview too, at PreviewPathFor(output)
  bool compress = false;  // gzip .h5 outputs (storage::MotionWriteOptions::compress)
};

struct SongOutcome {
  enum class Status { kGenerated, kSkipped, kFailed };
  std::string song;
  std::string output;
  Status status = Status::kFailed;
  std::string error;  // for kFailed
  int frames = 0;
  int beat_intervals = 0;
  PhaseTimings timings;
};

const char* ToString(SongOutcome::Status status);

struct BatchSummary {
  std::vector<SongOutcome> songs;  // in job order
  int generated = 0, skipped = 0, failed = 0;
  double wall_seconds = 0.0;
  double SongsPerSecond() const { return wall_seconds > 0 ? generated / wall_seconds : 0.0; }
};

// Audio files among `inputs` (files as given; folders: the audio files directly inside, by
// name). Throws Error(kNotFound) for an input that does not exist.
std::vector<std::string> FindSongs(const std::vector<std::string>& inputs);

// One job per song, outputs in `folder` as <stem>.<format>; songs with the same stem get -2, -3.
std::vector<BatchJob> PlanBatch(const std::vector<std::string>& songs, const std::string& folder,
                                const std::string& format);

// The preview path of a motion output: OUT-stem.html beside it (`--preview` of generate and batch).
std::string PreviewPathFor(const std::string& motion_output);

BatchSummary RunBatch(const Generator& generator, const std::vector<BatchJob>& jobs,
                      const BatchSettings& settings, ProgressSink& progress);

nlohmann::json BatchSummaryJson(const BatchSummary& summary, const Generator& generator,
                                const BatchSettings& settings);

}  // namespace choreo::search
