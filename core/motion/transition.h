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

// Inertialization (motion matching: Bollo's inertialization, with the critically damped offset
// of Holden's "Dead Blending"/spring articles): the incoming motion from `junction` on is offset
// so that at the junction it continues the outgoing pose and velocity (extrapolated from the two
// frames before the junction), and the offset decays as a critically damped spring of
// `half_life` frames, x(t) = e^(-y t) (x0 + (v0 + y x0) t) with y = 2 ln 2 / half_life, until
// frame `end` (exclusive; the next junction or the motion's end). The root offset and every
// joint's rotation offset (a rotation vector, applied on the left) decay alike. Frames before
// the junction do not change, so no beat moves and position and velocity stay continuous.
// Needs two frames before the junction and one after it; otherwise nothing changes. Throws
// Error(kInvalidInput) for half_life <= 0 or frames outside the motion.
void Inertialize(Motion* motion, int junction, int end, double half_life);

}  // namespace choreo::motion
