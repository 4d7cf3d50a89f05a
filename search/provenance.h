// Provenance of a generated dance: JSON beside the motion file (OUT.<ext>.provenance.json for
// OUT.<ext>, so two formats of one name keep their own) saying, for every beat interval, which
// source track and frames it came from, at what stretch, and whether a transition was blended; plus
// the song, the database and the settings. `choreo preview` and `choreo eval` read it;
// docs/search.md describes every key.
//
//   {"format": "choreo-provenance", "version": 1, "fps": 60, "frames": N,
//    "song": "<path>", "song_info": {...}, "beat_frames": [...],
//    "database": {...}, "settings": {...}, "retrieved_music": [...], "path_cost": ...,
//    "segments": [{"start_frame", "end_frame", "track", "source_first_frame",
//                  "source_last_frame", "stretch", "transition", "music", "segment"}, ...],
//    "fills": [...], "warnings": [...], "output_file": {"bytes", "checksum"},
//    "preview_file": {"bytes", "checksum"} (batch --preview only)}
// Nothing in it depends on the run (no timings), so equal runs write equal bytes.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "search/generator.h"

namespace choreo::search {

inline constexpr int kProvenanceVersion = 1;

// OUT.<ext>.provenance.json for OUT.<ext> (dir/dance.bvh -> dir/dance.bvh.provenance.json).
std::string ProvenancePath(const std::string& output);

// The settings object of the provenance: what decides the dance (a rerun compares it).
nlohmann::json SettingsJson(const Generator& generator, const GenerateSettings& settings);

nlohmann::json ProvenanceJson(const Generation& generation, const Generator& generator,
                              const GenerateSettings& settings, const std::string& song_path,
                              const std::string& output);

// Writes `provenance` atomically, with "output_file": the size and XXH64 checksum of the motion
// file `output` as written (already complete), by which a rerun recognises a damaged output.
void WriteProvenance(const std::string& path, nlohmann::json provenance, const std::string& output);
// True when `output` still has the size and checksum its provenance recorded.
bool OutputFileMatches(const nlohmann::json& provenance, const std::string& output);

// Adds "preview_file": the size and checksum of the HTML preview `preview` (written after the
// provenance, which it embeds) to the provenance at `provenance_path`, rewritten atomically.
void RecordPreviewFile(const std::string& provenance_path, const std::string& preview);
// True when `preview` still has the size and checksum its provenance recorded.
bool PreviewFileMatches(const nlohmann::json& provenance, const std::string& preview);

}  // namespace choreo::search
