// Song analysis for generation (docs/architecture.md, Generation, input): the song's frames
// labelled with the database's stored codebook, the input segments between consecutive beats, and
// the cumulative label PDFs Q(0..i) the DP matches (Eq. 12), plus the whole song's PDF for the
// retriever.
#pragma once

#include <cstdint>
#include <vector>

#include "core/audio/music_features.h"
#include "core/stats/codebook.h"

namespace choreo::search {

struct SongAnalysis {
  double fps = 60.0;
  double duration_seconds = 0.0;
  double tempo_bpm = 0.0;
  // Frames of the dance: the song's length at fps, round(duration * fps), at least 1.
  int frame_count = 0;
  std::vector<std::uint16_t> labels;  // frame_count codebook labels
  // Beat frames inside [0, frame_count), ascending and distinct. Input segment i runs from
  // beats[i] to beats[i + 1]; with fewer than two beats there are no input segments.
  std::vector<int> beats;
  std::vector<int> segment_lengths;    // beats.size() - 1: beats[i + 1] - beats[i]
  std::vector<float> segment_counts;   // segments x clusters: labels of [beats[i], beats[i+1])
  std::vector<float> cumulative_pdfs;  // segments x clusters: Q(0..i), smoothed, sums to 1
  std::vector<float> pdf;              // clusters: the whole song's PDF, smoothed
  int clusters = 0;

  int segments() const { return static_cast<int>(segment_lengths.size()); }
};

// Labels `features` (34 values per frame, at `features.fps`) with `codebook` and cuts them at the
// beats. `pdf_epsilon` is the database's additive smoothing per bin (> 0). Throws
// Error(kInvalidInput) for features the codebook does not fit or a song without frames.
SongAnalysis AnalyzeSong(const audio::MusicFeatures& features, const stats::Codebook& codebook,
                         double pdf_epsilon);

}  // namespace choreo::search
