// The HTML preview: one self-contained page (no network at view time) that plays a dance in 3D
// in sync with its song, with a timeline of beats and, given the provenance of a generated dance,
// the source of every segment and the seams between them. The page's source is
// preview/player/player.{html,css,js}, built into the binary; docs/preview.md describes it.
//
// For commands that end with a preview (generate, batch, demo):
//   storage::PreviewOptions options;
//   options.song_path = song;             // optional: embedded, and its beats mark the timeline
//   options.provenance_text = json_text;  // or provenance_path; optional
//   storage::WritePreview(out_html, motion, options);
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/motion/motion.h"

namespace choreo::storage {

// One beat interval of a generated dance, as read from its provenance JSON.
struct PreviewSegment {
  int start_frame = 0;  // output frames of the dance, [start_frame, end_frame]
  int end_frame = 0;
  std::string track;            // source track name
  int source_first_frame = -1;  // -1 when the file does not say
  int source_last_frame = -1;
  double stretch = 0.0;     // output length / source length; 0 when not given
  bool transition = false;  // a blended transition leads into this segment
  bool seam = false;        // storage::IsSeam with the previous segment (storage/provenance.h)
};

struct PreviewProvenance {
  std::vector<PreviewSegment> segments;  // sorted by start_frame
  std::vector<int> beat_frames;          // "beat_frames" if the file lists them, else empty
};

// Reads the provenance JSON tolerantly: a top-level "segments" array (or the array itself) of
// objects with "start_frame" (required), "end_frame", "track", "source_first_frame",
// "source_last_frame", "stretch", "transition"; unknown keys are ignored. A top-level "fps"
// different from `motion_fps` rescales the frames. Malformed files are Error(kFormat) naming it.
PreviewProvenance ParsePreviewProvenance(const std::string& json_text, double motion_fps,
                                         const std::string& name_for_errors);

// A song as the page embeds it.
struct PreviewSong {
  std::string name;   // file name, shown in the page
  std::string mime;   // e.g. audio/ogg
  std::string bytes;  // the file (compressed formats) or its Ogg Vorbis transcode
  bool transcoded = false;
};

// Reads `path` for embedding. MP3, Ogg (Vorbis, Opus) and FLAC are embedded as they are; any
// other format libsndfile reads (WAV, AIFF, ...) is transcoded to Ogg Vorbis to keep the page
// small, unless `as_is`. Missing file: Error(kNotFound); unreadable audio: Error(kFormat).
PreviewSong LoadPreviewSong(const std::string& path, bool as_is = false);

// Everything the page shows besides the motion.
struct PreviewContent {
  std::string title;
  std::optional<PreviewSong> song;
  std::vector<double> beat_seconds;  // timeline markers
  std::string beat_source;           // "song", "provenance" or "" (none)
  std::vector<PreviewSegment> segments;
};

// The page as a string. Validates `motion` (naming `motion_name` in errors).
std::string BuildPreviewHtml(const motion::Motion& motion, const PreviewContent& content,
                             const std::string& motion_name = "motion");

struct PreviewOptions {
  std::string song_path;               // empty: a silent preview
  std::string provenance_path;         // empty: none (unless provenance_text is set)
  std::string provenance_text;         // provenance JSON already in memory; wins over the path
  std::string title;                   // default: the output file's stem
  std::string motion_name = "motion";  // names the motion in error messages (usually its file)
  // Beats to mark, in seconds. Unset: analysed from the song (storage::AnalyzeAudioFile), else
  // the provenance's beats or segment starts.
  std::optional<std::vector<double>> beat_seconds;
  bool song_as_is = false;  // embed the song file unchanged (see LoadPreviewSong)
};

// What was written, for the command to report.
struct PreviewSummary {
  std::size_t html_bytes = 0;
  std::size_t motion_bytes = 0;  // base64 characters of motion data
  std::size_t song_bytes = 0;    // base64 characters of the embedded song
  int frames = 0;
  int beats = 0;
  int segments = 0;
  int seams = 0;
  std::string beat_source;
  bool song_transcoded = false;
};

// Reads the song and provenance, builds the page and writes it atomically to `path`.
PreviewSummary WritePreview(const std::string& path, const motion::Motion& motion,
                            const PreviewOptions& options = {});

}  // namespace choreo::storage
