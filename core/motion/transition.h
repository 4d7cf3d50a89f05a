// Transition blending at a junction between two segments (the paper's 5 + 5 -> 3 frames), in
// place, keeping the motion's length and every frame's time (so every beat stays where it was).
//
// The `blend_frames` frames centred on the junction are replaced by a bridge from the last kept
// frame before them to the first kept frame after: a cubic Hermite for the root and the
// quaternion cubic (spline.h) for every joint, whose end velocities are the derivatives of
// least-squares quadratics through the `context_before` frames before the bridge and the
// `context_after` frames after it. The result joins both sides with continuous position and
// velocity. The junction frame itself keeps its index; only the pose there changes.
#pragma once

#include "core/motion/motion.h"

namespace choreo::motion {

struct TransitionSettings {
  int context_before = 5;  // frames of the outgoing segment fitted for the bridge's start velocity
  int context_after = 5;   // frames of the incoming segment fitted for its end velocity
  int blend_frames = 3;    // frames replaced, centred on the junction; >= 1
};

// Blends the transition at `junction` (the first frame of the incoming segment): frames
// junction - blend_frames / 2 ... junction - blend_frames / 2 + blend_frames - 1 are replaced.
// Near the motion's ends the contexts shrink to the frames there are (one frame: zero velocity);
// if no frame is left on one side, nothing changes. Throws Error(kInvalidInput) for settings out
// of range or a junction outside the motion.
void BlendTransition(Motion* motion, int junction, const TransitionSettings& settings = {});

}  // namespace choreo::motion
