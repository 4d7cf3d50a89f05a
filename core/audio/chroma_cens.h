// Chroma energy normalised statistics, as librosa.feature.chroma_cens (0.10.2, REFERENCE.md
// section 2.12): CQT magnitudes folded to 12 pitch classes, L1-normalised, quantised to
// {0, .25, .5, .75, 1}, smoothed over 41 frames with a Hann window, then L2-normalised.
#pragma once

#include <vector>

namespace choreo::audio {

struct ChromaCensSettings {
  int n_chroma = 12;
  int bins_per_octave = 36;  // of the CQT; a multiple of n_chroma
  int win_len_smooth = 41;   // >= 1; the Hann window has win_len_smooth + 2 points
};

// Folds CQT rows into chroma: chroma[c, t] += rows of pitch class c, for a run of rows
// (first_row .. first_row + rows - 1, each `frames` long) at a time. `chroma` is n_chroma rows
// `chroma_stride` apart (0: `frames`), zeroed by the caller; pass chroma + t0 and the full frame
// count as the stride to fold a block of frames t0 .. t0 + frames - 1.
void AccumulateChroma(const float* cqt_rows, int first_row, int rows, int frames,
                      const ChromaCensSettings& settings, float* chroma, int chroma_stride = 0);

// CENS from folded chroma (n_chroma, frames), in place.
void ChromaToCens(float* chroma, int frames, const ChromaCensSettings& settings = {});

}  // namespace choreo::audio
