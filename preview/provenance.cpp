// The provenance of a generated dance as the preview shows it: its beat intervals at the motion's
// frame rate, each marked with the one seam rule (storage/provenance.h).
#include <algorithm>

#include "preview/html.h"
#include "storage/provenance.h"

namespace choreo::storage {

PreviewProvenance ParsePreviewProvenance(const std::string& json_text, double motion_fps,
                                         const std::string& name_for_errors) {
  Provenance record = ParseProvenance(json_text, name_for_errors, motion_fps);
  std::stable_sort(record.segments.begin(), record.segments.end(),
                   [](const ProvenancePiece& a, const ProvenancePiece& b) {
                     return a.start_frame < b.start_frame;
                   });
  PreviewProvenance out;
  for (std::size_t i = 0; i < record.segments.size(); ++i) {
    const ProvenancePiece& piece = record.segments[i];
    PreviewSegment s;
    s.start_frame = piece.start_frame;
    s.end_frame = piece.end_frame;
    if (s.end_frame < s.start_frame) {  // absent or inconsistent: up to the next segment
      s.end_frame =
          i + 1 < record.segments.size() ? record.segments[i + 1].start_frame : s.start_frame;
    }
    s.track = piece.track;
    s.source_first_frame = piece.source_first_frame;
    s.source_last_frame = piece.source_last_frame;
    s.stretch = piece.stretch;
    s.transition = piece.transition == 1;
    s.seam = i == 0 ? piece.transition == 1 : IsSeam(record.segments[i - 1], piece);
    out.segments.push_back(std::move(s));
  }
  out.beat_frames = std::move(record.beat_frames);
  std::sort(out.beat_frames.begin(), out.beat_frames.end());
  return out;
}

}  // namespace choreo::storage
