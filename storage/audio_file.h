// Audio decoding for analysis: any format libsndfile reads, mixed to mono by the channel mean,
// resampled with soxr (high quality) to the analysis rate (not resampled when already there).
#pragma once

#include <string>
#include <vector>

#include "core/audio/analysis.h"

namespace choreo::storage {

struct DecodedAudio {
  double sample_rate = 0.0;      // of `samples`
  double source_sample_rate = 0.0;
  int source_channels = 0;
  std::size_t source_frames = 0;  // sample frames decoded from the file
  std::vector<float> samples;    // mono
};

// Decodes `path` and resamples to `target_rate` Hz. Errors name the file.
DecodedAudio LoadAudio(const std::string& path, double target_rate);

// LoadAudio at the analysis rate, then audio::AnalyzeSamples.
audio::MusicFeatures AnalyzeAudioFile(const std::string& path,
                                      const audio::AnalysisSettings& settings = {});

}  // namespace choreo::storage
