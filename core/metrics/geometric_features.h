// Geometric ("manual", Mueller et al.) features (FID_g, Dist_g): 32 boolean pose and motion
// predicates evaluated on frames t = 1..T-1 and averaged over time into firing rates in [0, 1],
// from aistplusplus_api features/manual.py after its joint-order fix 091f00b (REFERENCE.md 1.2).
//
// Kept as published, in both metric modes: velocities are scaled by 120 (time_per_frame = 1/120)
// although AIST++ is 60 fps, the 4th joint of f_move is ignored (features 5 and 6 are identical),
// and a degenerate direction (zero-length vector, NaN angle) makes a predicate false. The body
// scale constants come from the hard-coded rest-pose coordinates of manual.py.
#pragma once

#include <array>

#include "core/motion/motion.h"

namespace choreo::metrics {

inline constexpr int kGeometricFeatureDim = 32;
inline constexpr int kGeometricMinFrames = 2;

struct GeometricSettings {
  // Frames per second the velocity predicates assume (manual.py: 1/120). Range (0, 1000].
  double velocity_fps = 120.0;

  void Validate() const;  // throws Error(kUsage)
};

using GeometricFeatureVector = std::array<double, kGeometricFeatureDim>;

// Firing rates of the 32 predicates on `joints` (at least kGeometricMinFrames frames, finite).
GeometricFeatureVector GeometricFeatures(const motion::JointPositions& joints,
                                         const GeometricSettings& settings = {});

// The manual.py body-scale constants: humerus length, shoulder width, hip width (metres).
struct BodyScale {
  double humerus = 0, shoulder_width = 0, hip_width = 0;
};
BodyScale ManualFeatureBodyScale();

}  // namespace choreo::metrics
