#include "search/generation_preview.h"

#include <filesystem>
#include <vector>

#include "search/provenance.h"

namespace choreo::search {

storage::PreviewSummary WriteGenerationPreview(const std::string& html_path,
                                               const std::string& song_path,
                                               const std::string& motion_output,
                                               const Generation& generation) {
  storage::PreviewOptions options;
  options.song_path = song_path;
  options.provenance_path = ProvenancePath(motion_output);
  options.motion_name = motion_output;
  // The beats the dance was cut to, not a second analysis of the song.
  std::vector<double> beats;
  for (const int frame : generation.song.beats) beats.push_back(frame / generation.song.fps);
  options.beat_seconds = beats;
  return storage::WritePreview(html_path, generation.dance.motion, options);
}

std::string PreviewPathFor(const std::string& motion_output) {
  return std::filesystem::path(motion_output).replace_extension(".html").string();
}

}  // namespace choreo::search
