// The settings a dance database was built with, as the manifest's "settings" object records them
// (docs/architecture.md, "File formats"): parsed once into a typed struct, with the default of
// every setting an older database lacks in this one place. The indexer writes it, storage reads
// it; new settings are additive, a change of meaning bumps kDatabaseSettingsVersion.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "core/audio/analysis.h"
#include "core/stats/codebook.h"

namespace choreo::storage {

// Version of the "settings" object's keys and meanings (its "settings_version"; absent = 1).
inline constexpr int kDatabaseSettingsVersion = 1;
// Motion and music frames per second: AIST++'s motion rate, at which music is analysed too.
inline constexpr double kDatabaseFps = 60.0;
// Added to every label count before a label PDF is normalised, so that no bin is zero.
inline constexpr double kDefaultPdfEpsilon = 0.5;

// Where the corpus came from (informational: nothing reads it back to decide anything).
struct DatabaseCorpus {
  std::string layout;  // "aist" or "manifest"
  std::string folder;
  std::string manifest;
  std::string music_folder;
  std::string split;
};

struct DatabaseSettings {
  int settings_version = kDatabaseSettingsVersion;
  std::string choreo_version;  // of the build; empty when the manifest does not say
  double fps = kDatabaseFps;
  int hop = audio::kHopLength;  // samples per frame
  double sample_rate = audio::AnalysisSampleRate(kDatabaseFps);
  int feature_dim = audio::kMusicFeatureDim;
  stats::CodebookSettings codebook;
  double pdf_epsilon = kDefaultPdfEpsilon;
  bool aist_tempo_hints = false;
  double default_start_bpm = audio::AnalysisSettings{}.start_bpm;
  // Databases from before the setting existed were analysed with librosa's CQT.
  audio::CqtAlgorithm chroma_cqt = audio::CqtAlgorithm::kLibrosaOctaves;
  std::int64_t shard_frames = 0;
  int gzip_level = 0;
  DatabaseCorpus corpus;
};

// The "settings" object the manifest stores: every field, plus fixed descriptions of the
// features, the segments and the quaternion order for a reader of the file.
nlohmann::json DatabaseSettingsJson(const DatabaseSettings& settings);

// Reads a manifest's "settings" object; a missing key takes its default. A value of the wrong
// type or out of range is Error(kFormat) naming `manifest_path` and the key; a newer
// settings_version is Error(kSchemaMismatch).
DatabaseSettings ParseDatabaseSettings(const nlohmann::json& settings,
                                       const std::string& manifest_path);

}  // namespace choreo::storage
