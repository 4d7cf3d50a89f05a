// A deterministic synthetic dance for tests that need a motion without ../shared: the dancer
// circles the floor while swinging arms and legs, so every frame differs from the last.
#pragma once

#include "core/motion/motion.h"

namespace choreo::testing {

// `frames` frames at `fps`; beats (hip bobs) every `beat_seconds`.
motion::Motion SyntheticDance(int frames, double fps = 60.0, double beat_seconds = 0.5);

}  // namespace choreo::testing
