#include "cli/generation_preview.h"

#include <vector>

#include "search/provenance.h"

namespace choreo::cli {

storage::PreviewSummary WriteGenerationPreview(const std::string& html_path,
                                               const std::string& song_path,
                                               const std::string& motion_output,
                                               const search::Generation& generation) {
  storage::PreviewOptions options;
  options.song_path = song_path;
  options.provenance_path = search::ProvenancePath(motion_output);
  options.motion_name = motion_output;
  // The beats the dance was cut to, not a second analysis of the song.
  std::vector<double> beats;
  for (const int frame : generation.song.beats) beats.push_back(frame / generation.song.fps);
  options.beat_seconds = beats;
  return storage::WritePreview(html_path, generation.dance.motion, options);
}

}  // namespace choreo::cli
