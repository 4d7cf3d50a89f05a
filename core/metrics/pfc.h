// EDGE's Physical Foot Contact score (eval/eval_pfc.py; REFERENCE.md 1.6). Per clip:
//   a(t)  = |root acceleration| by second differences, its up component clamped to >= 0, divided
//           by its maximum over the clip;
//   v_f(t)= horizontal speed |f[t+2] - f[t+1]| (metres per frame) of the feet
//           (lankle, ltoes, rankle, rtoes);
//   PFC   = 10000 * mean_t( min(v_lankle, v_ltoes) * min(v_rankle, v_rtoes) * a(t) ).
// EDGE averages the per-clip values. EDGE works at 30 fps with z up; choreo's joints are y up, and
// motion at a multiple of 30 fps is taken every (fps / 30)-th frame first, so that the per-frame
// foot speeds, and so the numbers, compare with EDGE's. (DT cancels in a(t)/max.)
#pragma once

#include "core/motion/motion.h"

namespace choreo::metrics {

struct PfcSettings {
  double evaluation_fps = 30.0;  // EDGE's rate; 0 = evaluate at the motion's own rate
  void Validate() const;         // throws Error(kUsage)
};

// Frames needed after resampling: two differences of the root.
inline constexpr int kPfcMinFrames = 3;

// `fps` is the rate of `joints`; it must be an integer multiple of evaluation_fps (within 1e-6)
// unless evaluation_fps is 0 (throws Error(kInvalidInput)). A clip whose root never accelerates
// scores 0 (EDGE would divide 0 by 0).
double PhysicalFootContact(const motion::JointPositions& joints, double fps,
                           const PfcSettings& settings = {});

}  // namespace choreo::metrics
