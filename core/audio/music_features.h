// MusicFeatures: what the indexer and the search need from a piece of music. Per frame (Table I
// of the paper, 34 values): onset strength (1), MFCC (20), chroma CENS (12), onset-peak one-hot
// (1); plus the beat frames of the librosa beat tracker. Frames are at `fps` (60 by default, the
// AIST++ motion rate): frame t is centred on sample 512 t at fps * 512 Hz.
#pragma once

#include <cstddef>
#include <vector>

namespace choreo::audio {

inline constexpr int kOnsetColumn = 0;
inline constexpr int kMfccFirstColumn = 1;
inline constexpr int kMfccCount = 20;
inline constexpr int kChromaFirstColumn = 21;
inline constexpr int kChromaCount = 12;
inline constexpr int kPeakColumn = 33;
inline constexpr int kMusicFeatureDim = 34;

struct MusicFeatures {
  double fps = 60.0;
  double duration_seconds = 0.0;  // of the analysed samples
  double tempo_bpm = 0.0;         // 0 when there are no beats
  int frame_count = 0;
  std::vector<float> frames;     // frame_count * kMusicFeatureDim, frame-major
  std::vector<int> beat_frames;  // ascending; empty for silence

  const float* Frame(int t) const { return frames.data() + std::size_t(t) * kMusicFeatureDim; }
};

}  // namespace choreo::audio
