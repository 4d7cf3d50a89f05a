// Deterministic synthetic media for tests that must not depend on ../shared: a dance whose every
// frame differs from the last, and a song of clicks on a steady beat over a chord.
#pragma once

#include <string>

#include "core/motion/motion.h"

namespace choreo::testing {

// `frames` frames at `fps`; beats (hip bobs) every `beat_seconds`.
// The dancer circles the floor while swinging arms and legs.
motion::Motion SyntheticDance(int frames, double fps = 60.0, double beat_seconds = 0.5);

// SyntheticDance(frames) written to `path` as an AIST++ pickle (smpl_scaling 1).
void WriteSyntheticDance(const std::string& path, int frames);

// Writes `seconds` of stereo audio at `sample_rate`: a 10 ms click every `beat_seconds` from
// `first_beat` over a quiet A minor chord. The format follows the extension (.wav, .flac, .ogg).
void WriteSyntheticSong(const std::string& path, double seconds, double beat_seconds = 0.5,
                        double first_beat = 0.5, int sample_rate = 44100);

}  // namespace choreo::testing
