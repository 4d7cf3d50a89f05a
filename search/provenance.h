// The provenance of a generated dance from the generation: the record storage/provenance.h
// defines (its keys, reader, writer and seam rule), filled from a Generation.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "search/generator.h"
#include "storage/provenance.h"

namespace choreo::search {

using storage::kProvenanceVersion;
using storage::OutputFileMatches;
using storage::PreviewFileMatches;
using storage::RecordPreviewFile;
using storage::WriteProvenance;

// OUT.<ext>.provenance.json for OUT.<ext> (dir/dance.bvh -> dir/dance.bvh.provenance.json).
std::string ProvenancePath(const std::string& output);

// One beat interval or fill of a synthesis as the provenance records it.
storage::ProvenancePiece ProvenancePieceOf(const PlacedSegment& placed,
                                           const storage::DatabaseIndex& index);

// The settings object of the provenance: what decides the dance (a rerun compares it).
nlohmann::json SettingsJson(const Generator& generator, const GenerateSettings& settings);

nlohmann::json ProvenanceJson(const Generation& generation, const Generator& generator,
                              const GenerateSettings& settings, const std::string& song_path,
                              const std::string& output);

}  // namespace choreo::search
