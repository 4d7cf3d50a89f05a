// One `choreo eval` run as a library call: expand the predicted and ground-truth paths, read the
// provenance of generated dances, match and analyse their music, evaluate (core/metrics), and
// the report as JSON (docs/eval.md lists its keys). The command only parses options and prints.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/metrics/evaluation.h"
#include "core/progress.h"
#include "eval/entry_source.h"

namespace choreo::eval {

struct EvaluationRequest {
  std::vector<std::string> pred, gt;  // PATHs as ExpandPaths takes them
  std::string music_dir;              // "" = none
  metrics::EvaluationSettings settings;
};

// Entries with provenance read and music matched, ready to evaluate.
struct PreparedSet {
  std::vector<MotionEntry> entries;
  std::vector<DanceProvenance> provenance;  // parallel to entries
};
PreparedSet PrepareSet(std::vector<MotionEntry> entries, const std::string& music_dir);

struct EvaluationRun {
  metrics::EvaluationReport report;
  std::unique_ptr<EntrySource> pred, gt;
};

// The settings (Error(kUsage)) and the music folder (Error(kNotFound)).
void ValidateRequest(const EvaluationRequest& request);

// Validates the settings (kUsage) and the music folder (kNotFound), then evaluates. The report's
// notes start with the expansion's notes and end with a hint when BeatAlign lacked music.
EvaluationRun RunEvaluation(const EvaluationRequest& request, ProgressSink& progress);

// Every number and every setting (the `choreo eval --json` file).
nlohmann::json ReportJson(const EvaluationRun& run, const EvaluationRequest& request);

}  // namespace choreo::eval
