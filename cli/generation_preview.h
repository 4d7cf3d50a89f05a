// The HTML preview of a generated dance (`--preview` on generate, batch and demo): the page of
// preview/html.h with the song, the beats the generation used, and its provenance. It lives in the
// CLI because it joins search (the generation) and preview (the page), which do not include each
// other.
#pragma once

#include <string>

#include "preview/html.h"
#include "search/generator.h"

namespace choreo::cli {

// Writes `html_path` for the dance `generation` made for `song_path` and written to
// `motion_output` (whose provenance file, beside it, marks the segments and seams).
storage::PreviewSummary WriteGenerationPreview(const std::string& html_path,
                                               const std::string& song_path,
                                               const std::string& motion_output,
                                               const search::Generation& generation);

}  // namespace choreo::cli
