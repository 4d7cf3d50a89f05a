// Music analysis from samples already at the analysis rate (fps * 512 Hz): the librosa 0.10.2
// chain of ../shared/REFERENCE.md section 2, and the paper's 34-value feature matrix.
#pragma once

#include <cstddef>

#include "core/audio/music_features.h"

namespace choreo::audio {

struct AnalysisSettings {
  double fps = 60.0;         // 60 (30720 Hz) or 30 (15360 Hz); hop is always 512 samples
  double start_bpm = 120.0;  // the tempo prior's centre for beat tracking (librosa's default)
};

// Sample rate analysis runs at: fps * 512.
inline double AnalysisSampleRate(double fps) { return fps * 512.0; }

// Features and beats of mono samples at AnalysisSampleRate(settings.fps). Silence gives an empty
// beat list (and a warning); NaN/Inf samples are Error(kInvalidInput).
MusicFeatures AnalyzeSamples(const float* samples, std::size_t count,
                             const AnalysisSettings& settings);

}  // namespace choreo::audio
