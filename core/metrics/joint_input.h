// What every motion metric takes: FK joint positions (core/motion JointPositions, metres, y up,
// AIST++ joint order), checked once, plus the two preprocessing steps of the Bailando protocol.
#pragma once

#include <string>

#include "core/motion/motion.h"

namespace choreo::metrics {

// Throws Error(kInvalidInput) naming `what` if `joints` is malformed (size does not match
// frames x 24 x 3), holds a NaN or infinite value, or has fewer than `min_frames` frames; the
// message says which metric (`needed_by`) needs them.
void CheckJoints(const motion::JointPositions& joints, int min_frames, const std::string& what,
                 const std::string& needed_by);

// Bailando's "zero start": frame 0's root position subtracted from every joint of every frame
// (REFERENCE.md 1.0). The published kinetic acceleration term is not translation invariant, so
// this changes published FID_k.
motion::JointPositions ZeroStart(const motion::JointPositions& joints);

// The first `max_frames` frames (Bailando crops generated dances to 1200 = 20 s at 60 fps).
// max_frames <= 0 keeps everything.
motion::JointPositions CropFrames(const motion::JointPositions& joints, int max_frames);

}  // namespace choreo::metrics
