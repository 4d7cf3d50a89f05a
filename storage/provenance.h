// The provenance of a generated dance, as one typed record with its reader, its writer and the
// one rule for seams. The file is JSON beside the motion (OUT.<ext>.provenance.json for OUT.<ext>,
// so two formats of one name keep their own) saying, for every beat interval, which source track
// and frames it came from, at what stretch, and whether a transition was blended; plus the song,
// the database and the settings. `choreo generate` and `batch` write it (search/provenance),
// `choreo preview`, `choreo eval` and `batch`'s resume read it here. docs/search.md describes
// every key.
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

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace choreo::storage {

inline constexpr int kProvenanceVersion = 1;
inline constexpr const char* kProvenanceFormat = "choreo-provenance";

// One stretch of output frames (a beat interval or a fill) and where it came from. Readers take
// what a file states; "not stated" values are those below.
struct ProvenancePiece {
  int start_frame = 0;  // output frames [start_frame, end_frame], inclusive: beat intervals share
  int end_frame = -1;   // their boundary frame with the next, fills do not; -1: not stated
  std::string track;    // the source track; "": not stated (null)
  int source_first_frame = -1,
      source_last_frame = -1;  // frames of the source track; -1: not stated
  double stretch = 0.0;        // output / source frames; 0: not stated
  int transition = -1;  // 1: a transition was blended (or inertialized) at start_frame; 0: not;
                        // -1: not stated
  // Beat multiples (search/assembly.h, PlacedSegment): written by choreo, read back as given.
  int song_beats = 1, source_beats = 1, part = 0;
  int inner_source_beat = -1;  // -1: none
  std::string music;           // the music id of the track; "": none
  int segment = -1;            // the database segment; -1: none (fills)
};

// Whether the junction into `next` from `previous` (the piece before it in output order) is a
// seam: a place where the dance is not its source's own continuation. It is one when `next` says
// a transition was made there; otherwise it is one when the file says enough to know: both
// name their track and the tracks differ, or both name the same track and their source frames
// and `previous`' end frame, and the source does not advance as the output does. The
// assembly (search/assembly.cpp) joins consecutive source segments on their shared
// boundary frame (the output shares it too: a step of 0 in both) and its fills one frame on
// (a step of 1 in both), so the source steps from `previous.source_last_frame` to
// `next.source_first_frame` exactly as the output steps from `previous.end_frame` to
// `next.start_frame`. An unstated `previous.end_frame` is taken as `next.start_frame` (a shared
// boundary). What a file does not state is not called a seam.
bool IsSeam(const ProvenancePiece& previous, const ProvenancePiece& next);

// The record. Output frames are at `fps`.
struct Provenance {
  std::string output;  // the motion file it describes, as given to choreo generate
  double fps = 0.0;    // 0: not stated
  int frames = 0;      // the dance's length in frames; 0: not stated
  std::string song;    // the song, as given to choreo generate; "": not stated
  std::vector<int> beat_frames;
  std::vector<ProvenancePiece> segments;  // beat intervals, in output order
  std::vector<ProvenancePiece> fills;     // before the first beat, after the last
  nlohmann::json settings;  // what decides the dance (search::SettingsJson); null: not stated
  // The generation's own facts, written and read back as they are: "song_info", "database",
  // "retrieved_music", "candidates", "path_cost", "warnings".
  nlohmann::json details = nlohmann::json::object();
  // The motion file as written ("output_file"): its size and XXH64 checksum; "": not stated.
  std::uint64_t output_bytes = 0;
  std::string output_checksum;
  // The HTML preview as written ("preview_file", batch --preview); "": not stated.
  std::uint64_t preview_bytes = 0;
  std::string preview_checksum;
};

// OUT.<ext>.provenance.json for OUT.<ext> (dir/dance.bvh -> dir/dance.bvh.provenance.json).
std::string ProvenancePathFor(const std::string& motion_file);

nlohmann::json ProvenancePieceJson(const ProvenancePiece& piece);
nlohmann::json ProvenanceJson(const Provenance& provenance);  // without "output_file"

// Reads a provenance document (or, tolerantly, a bare array of beat intervals): the keys above
// when present, unknown keys ignored, so the file can grow. A piece's "track" may be a name, a
// number ("track N") or an object with a "name" or "id"; "transition" a boolean or a number.
// With `output_fps` > 0 and a stated "fps", output frames (start, end, beats) are rescaled to
// `output_fps` (source frames are not). Throws Error(kFormat) naming `name_for_errors` and the
// key for malformed JSON, a missing or non-numeric "start_frame", a negative one or an
// unsupported version.
Provenance ParseProvenance(const std::string& json_text, const std::string& name_for_errors,
                           double output_fps = 0.0);
Provenance ReadProvenance(const std::string& path, double output_fps = 0.0);

// Writes `provenance` atomically with "output_file": the size and checksum of the motion file
// `output` as written (already complete), by which a rerun recognises a damaged output.
void WriteProvenance(const std::string& path, nlohmann::json provenance, const std::string& output);
// True when `output` still has the size and checksum its provenance recorded.
bool OutputFileMatches(const Provenance& provenance, const std::string& output);

// Adds "preview_file": the size and checksum of the HTML preview `preview` (written after the
// provenance, which it embeds) to the provenance at `provenance_path`, rewritten atomically.
void RecordPreviewFile(const std::string& provenance_path, const std::string& preview);
// True when `preview` still has the size and checksum its provenance recorded.
bool PreviewFileMatches(const Provenance& provenance, const std::string& preview);

}  // namespace choreo::storage
