// Onset peaks, as librosa.onset.onset_detect (0.10.2, REFERENCE.md section 2.6): the envelope is
// normalised to [0, 1], then librosa.util.peak_pick's greedy scan picks frames that are the max
// of [n - pre_max, n + post_max) and at least delta above the mean of [n - pre_avg, n + post_avg).
#pragma once

#include <cstdint>
#include <vector>

namespace choreo::audio {

struct PeakPickSettings {
  int pre_max = 1;   // frames before n in the max window, >= 0
  int post_max = 1;  // frames from n on in the max window, >= 1
  int pre_avg = 6;   // >= 0
  int post_avg = 7;  // >= 1
  float delta = 0.07f;
  int wait = 1;  // frames skipped after a peak, >= 0
  void Validate() const;

  // librosa's onset_detect defaults for a frame rate of sr / hop: ceil(0.03 sr // hop) etc.
  static PeakPickSettings OnsetDefaults(double sample_rate, int hop);
};

// librosa.util.peak_pick on `x` as given.
std::vector<std::int64_t> PeakPick(const float* x, int count, const PeakPickSettings& settings);

// onset_detect(onset_envelope=env, normalize=True): normalises a copy, then PeakPick. An envelope
// with no positive value, or with a non-finite one, has no peaks.
std::vector<std::int64_t> OnsetDetect(const float* env, int count,
                                      const PeakPickSettings& settings);

}  // namespace choreo::audio
