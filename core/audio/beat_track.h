// Dynamic-programming beat tracker (Ellis 2007), as librosa.beat.beat_track (0.10.2,
// REFERENCE.md section 2.8), ends included: the local score skips env[0], the first beat must
// reach 1% of the best local score, the last beat is the last local max of the cumulative score
// above half their median, and trimming uses librosa's slice of the smoothed beat strengths.
#pragma once

#include <cstdint>
#include <vector>

#include "core/audio/tempo.h"

namespace choreo::audio {

struct BeatTrackSettings {
  TempoSettings tempo;       // tempo.start_bpm is the prior's centre (librosa start_bpm)
  double tightness = 100.0;  // > 0
  bool trim = true;
  // > 0: the tempo is known (librosa beat_track's `bpm`); no tempo estimation, no prior.
  double fixed_bpm = 0.0;
};

struct BeatTrackResult {
  double tempo_bpm = 0.0;            // 0 when the envelope has no positive value
  std::vector<std::int64_t> frames;  // ascending
};

// beat_track(onset_envelope=env, sr, hop, start_bpm, tightness, trim). `mean_tempogram`, if
// given, is MeanTempogram(env, ...) already computed (the tempo then only re-weights the prior).
BeatTrackResult BeatTrack(const float* env, int frames, double sample_rate, int hop,
                          const BeatTrackSettings& settings,
                          const std::vector<double>* mean_tempogram = nullptr);

// The tracker itself for a known period in frames (librosa's __beat_tracker).
std::vector<std::int64_t> TrackBeats(const float* env, int frames, int period, double tightness,
                                     bool trim);

}  // namespace choreo::audio
