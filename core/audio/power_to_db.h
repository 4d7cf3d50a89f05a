// librosa.power_to_db (0.10.2, REFERENCE.md section 2.3): 10 log10(max(amin, x)) - 10
// log10(max(amin, ref)), then clipped below at (global max - top_db).
#pragma once

#include <cstddef>

namespace choreo::audio {

struct PowerToDbSettings {
  float ref = 1.0f;      // > 0
  float amin = 1e-10f;   // > 0
  double top_db = 80.0;  // >= 0; < 0 disables the clip
};

// In place over `count` values; the clip threshold is the max over all of them.
void PowerToDb(float* values, std::size_t count, const PowerToDbSettings& settings = {});

// The two halves of PowerToDb, for data that streams in blocks: the log (no clip), then the
// clip at max_db - top_db once the global max is known.
void PowerToDbNoClip(float* values, std::size_t count, const PowerToDbSettings& settings = {});
void ClipDb(float* values, std::size_t count, float max_db, const PowerToDbSettings& settings = {});

}  // namespace choreo::audio
