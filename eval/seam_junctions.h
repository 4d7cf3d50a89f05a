// The junctions of a stitched dance (core/metrics/seam_metrics.h) from where its pieces came
// from: read from the provenance JSON `choreo generate` writes (docs/search.md), or given by a
// caller that generated the dance in-process (bench/quality). One rule for both.
//
// The keys read (docs/eval.md): "song", and "segments" (beat intervals) and "fills" (before the
// first beat, after the last), read by storage/provenance.h.
#pragma once

#include <string>
#include <vector>

#include "core/metrics/seam_metrics.h"
#include "storage/provenance.h"

namespace choreo::eval {

// Every piece start after the first (in output order; pieces starting on the same frame count
// once) is a junction; it needed a transition when storage::IsSeam says so.
std::vector<metrics::Junction> JunctionsOf(std::vector<storage::ProvenancePiece> pieces);

struct DanceProvenance {
  std::string song;  // the song it was generated for; "" if not given
  std::vector<metrics::Junction> junctions;
};

// Reads a provenance file. A relative "song" is taken as `choreo generate` was given it (from
// the current folder) when it exists there, else relative to the provenance file. Throws
// Error(kFormat) naming the file and the key for a malformed file.
DanceProvenance ReadDanceProvenance(const std::string& path);

}  // namespace choreo::eval
