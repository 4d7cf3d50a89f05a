// The junctions of a stitched dance (core/metrics/seam_metrics.h) from where its pieces came
// from: read from the provenance JSON `choreo generate` writes (docs/search.md), or given by a
// caller that generated the dance in-process (bench/quality). One rule for both.
//
// The keys read (docs/eval.md): "song", and "segments" (beat intervals) and "fills" (before the
// first beat, after the last) with "start_frame" and optionally "track", "source_first_frame",
// "source_last_frame", "transition".
#pragma once

#include <string>
#include <vector>

#include "core/metrics/seam_metrics.h"

namespace choreo::eval {

// One piece of a stitched dance: its first output frame and, when known, its source.
struct SourcePiece {
  int start_frame = 0;
  std::string track;  // the source track, as any stable text; empty: not stated
  int source_first_frame = -1, source_last_frame = -1;  // -1: not stated
  int transition = -1;                                  // 1 blended, 0 not, -1 not stated
};

// Every piece start after the first (in output order; pieces starting on the same frame count
// once) is a junction. It needed a transition if the piece says so, or if it does not continue
// the previous piece in its source (known when both name their track and source frames: the
// same track, and this piece's first source frame is the previous one's last, since beat
// intervals share their boundary frame).
std::vector<metrics::Junction> JunctionsOf(std::vector<SourcePiece> pieces);

struct DanceProvenance {
  std::string song;  // the song it was generated for; "" if not given
  std::vector<metrics::Junction> junctions;
};

// Reads a provenance file. A relative "song" is taken as `choreo generate` was given it (from
// the current folder) when it exists there, else relative to the provenance file. Throws
// Error(kFormat) naming the file and the key for a malformed file.
DanceProvenance ReadDanceProvenance(const std::string& path);

}  // namespace choreo::eval
