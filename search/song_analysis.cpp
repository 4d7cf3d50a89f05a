#include "search/song_analysis.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/stats/histogram.h"

namespace choreo::search {

SongAnalysis AnalyzeSong(const audio::MusicFeatures& features, const stats::Codebook& codebook,
                         double pdf_epsilon) {
  codebook.Validate();
  Require(pdf_epsilon > 0 && std::isfinite(pdf_epsilon), ErrorKind::kInvalidInput,
          "song analysis: the PDF smoothing must be positive");
  Require(features.fps > 0, ErrorKind::kInvalidInput,
          "song analysis: the frame rate is not positive");
  Require(codebook.feature_dim == audio::kMusicFeatureDim, ErrorKind::kInvalidInput,
          "song analysis: the database codebook takes " + std::to_string(codebook.feature_dim) +
              " features per frame, the song has " + std::to_string(audio::kMusicFeatureDim));
  Require(features.frame_count > 0 &&
              features.frames.size() == std::size_t(features.frame_count) * audio::kMusicFeatureDim,
          ErrorKind::kInvalidInput, "song analysis: the song has no frames");

  SongAnalysis s;
  s.fps = features.fps;
  s.duration_seconds = features.duration_seconds;
  s.tempo_bpm = features.tempo_bpm;
  s.clusters = codebook.clusters;
  const long rounded = std::lround(features.duration_seconds * features.fps);
  s.frame_count = static_cast<int>(std::max(1L, rounded));
  // Frames past the analysed ones (rounding) repeat the last label.
  const int analysed = std::min(s.frame_count, features.frame_count);
  s.labels.resize(s.frame_count);
  stats::LabelFrames(codebook, features.frames.data(), std::size_t(analysed), s.labels.data());
  std::fill(s.labels.begin() + analysed, s.labels.end(), s.labels[analysed - 1]);

  for (int b : features.beat_frames) {
    if (b >= 0 && b < s.frame_count && (s.beats.empty() || b > s.beats.back()))
      s.beats.push_back(b);
  }
  const int K = s.clusters;
  const int segments = std::max(0, int(s.beats.size()) - 1);
  s.segment_lengths.resize(segments);
  s.segment_counts.assign(std::size_t(segments) * K, 0.0f);
  s.cumulative_pdfs.resize(std::size_t(segments) * K);
  std::vector<float> running(K, 0.0f);
  for (int i = 0; i < segments; ++i) {
    s.segment_lengths[i] = s.beats[i + 1] - s.beats[i];
    float* counts = s.segment_counts.data() + std::size_t(i) * K;
    stats::AccumulateLabelCounts(s.labels.data() + s.beats[i], std::size_t(s.segment_lengths[i]), K,
                                 counts);
    for (int b = 0; b < K; ++b) running[b] += counts[b];
    const std::vector<float> q = stats::PdfFromCounts(running.data(), K, pdf_epsilon);
    std::copy(q.begin(), q.end(), s.cumulative_pdfs.begin() + std::ptrdiff_t(i) * K);
  }
  s.pdf = stats::LabelPdf(s.labels.data(), s.labels.size(), K, pdf_epsilon);
  return s;
}

}  // namespace choreo::search
