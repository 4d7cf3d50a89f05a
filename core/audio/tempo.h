// Global tempo, as librosa.feature.tempo (0.10.2, REFERENCE.md section 2.7): the mean over frames
// of the autocorrelation tempogram (Hann window of ac_size seconds, centred with a linear ramp,
// each column normalised by its lag-0 value), weighted by a log-normal prior around start_bpm.
#pragma once

#include <vector>

namespace choreo::audio {

struct TempoSettings {
  double start_bpm = 120.0;  // centre of the prior, > 0
  double std_bpm = 1.0;      // prior width in octaves, > 0
  double ac_size = 8.0;      // tempogram window in seconds, > 0
  double max_tempo = 320.0;  // lags faster than this are excluded; <= 0 disables
  void Validate() const;
};

// Mean over frames of the normalised tempogram: `win_length` lags (int(ac_size * sr) // hop).
std::vector<double> MeanTempogram(const float* env, int frames, int win_length);

// Tempogram window in frames: int(ac_size * sr) // hop.
int TempogramWindow(double sample_rate, int hop, double ac_size);

// The BPM of lag l: 60 sr / (hop l); +inf for l = 0.
double LagToBpm(int lag, double sample_rate, int hop);

// Tempo (BPM) that maximises log1p(1e6 g) + log-prior over the lags of `mean_tempogram`.
double TempoFromTempogram(const std::vector<double>& mean_tempogram, double sample_rate, int hop,
                          const TempoSettings& settings);

// Both steps: librosa.feature.tempo(onset_envelope=env, ...)[0].
double EstimateTempo(const float* env, int frames, double sample_rate, int hop,
                     const TempoSettings& settings = {});

}  // namespace choreo::audio
