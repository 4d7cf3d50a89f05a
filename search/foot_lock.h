// Foot locking (docs/search.md, "Feet at seams"): a foot that stands still in the dance as it was
// assembled (the time-warped source segments, before seams are smoothed and before the floor
// leash) stays still in the output. Inertialization and the leash move the whole body, planted
// feet included, which PFC counts as sliding; here each planted foot is pinned where it landed in
// the output and the leg reaches it by two-bone IK (hip and knee turn, the foot keeps its global
// rotation). When the foot lifts, the pin's offset fades out over `release_frames`, so the swing
// rejoins the animation without a jump. Frames no pin touches keep their exact values.
#pragma once

#include "core/motion/motion.h"

namespace choreo::search {

struct FootLockSettings {
  bool enabled = true;
  // A foot is planted where, in the assembled dance, its ankle and ball both move slower than
  // this horizontally (m/s; AIST++'s capture jitter is 0.05-0.1)...
  double max_speed = 0.25;
  // ... and its lower joint is within this of the lowest foot joint within a second (metres).
  double max_height = 0.06;
  int release_frames = 8;  // frames over which a released pin's offset fades, >= 1

  void Validate() const;  // Error(kUsage) naming the option
};

// Pins the planted feet of `assembled` in `motion` (same frame count and rate). `assembled` is
// the motion whose foot contacts count; `motion` is changed in place (leg joints only).
void LockFeet(const motion::Motion& assembled, const FootLockSettings& settings,
              motion::Motion* motion);

}  // namespace choreo::search
