// Kinetic features (FID_k, Dist_k): 72 values, joint-major [KE_h(j), KE_v(j), EE(j)] for the 24
// joints, from aistplusplus_api features/kinetic.py (REFERENCE.md 1.1). KE is the mean squared
// windowed velocity (m^2/s^2, no 1/2, no mass) horizontally and vertically (y up); EE is the mean
// norm of the windowed acceleration.
//
// The published code computes the acceleration's first velocity as `p[m] - p[m-1] / frame_time`
// (operator precedence: only p[m-1] is divided; Bailando issue 46, mint issue 62). kPublished
// reproduces that, which makes EE depend on the distance from the origin; kCorrected uses
// `(p[m] - p[m-1]) / frame_time`. KE is the same in both.
#pragma once

#include <array>

#include "core/motion/motion.h"

namespace choreo::metrics {

inline constexpr int kKineticFeatureDim = 72;
// Fewer frames leave the acceleration window empty (a division by zero upstream).
inline constexpr int kKineticMinFrames = 3;

enum class AccelerationFormula { kPublished, kCorrected };

struct KineticSettings {
  double fps = 60.0;       // frame_time = 1 / fps; AIST++ motion is 60 fps. Range (0, 1000].
  int sliding_window = 2;  // frames either side of frame i; AIST++ uses 2. Range 0..30.
  AccelerationFormula acceleration = AccelerationFormula::kPublished;

  void Validate() const;  // throws Error(kUsage)
};

using KineticFeatureVector = std::array<double, kKineticFeatureDim>;

// Features of `joints` (at least kKineticMinFrames frames, finite; the caller checks, see
// joint_input.h). Computed in double; the published code returns float32.
KineticFeatureVector KineticFeatures(const motion::JointPositions& joints,
                                     const KineticSettings& settings = {});

}  // namespace choreo::metrics
