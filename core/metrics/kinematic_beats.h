// Kinematic beats (Bailando utils/beat_align_score.py calc_db; REFERENCE.md 1.5): the mean joint
// speed kinetic_vel[t] = mean_j |p[t+1, j] - p[t, j]| (T-1 values, metres per frame), smoothed
// by scipy.ndimage.gaussian_filter(., sigma = 5) (mode 'reflect', truncate 4), and its strict
// local minima (argrelextrema(., np.less): never the first or last value). Beat t is an index
// into kinetic_vel, i.e. the step from frame t to t + 1.
#pragma once

#include <vector>

#include "core/motion/motion.h"

namespace choreo::metrics {

inline constexpr int kKinematicBeatsMinFrames = 2;

struct KinematicBeatSettings {
  double sigma = 5.0;     // frames; range (0, 100]
  double truncate = 4.0;  // kernel radius = int(truncate * sigma + 0.5); range (0, 10]

  void Validate() const;  // throws Error(kUsage)
};

struct KinematicBeats {
  std::vector<double> smoothed_speed;  // T-1 values
  std::vector<int> beats;              // ascending indices into smoothed_speed
};

KinematicBeats DetectKinematicBeats(const motion::JointPositions& joints,
                                    const KinematicBeatSettings& settings = {});

// The pieces, exposed for tests and for other callers.
std::vector<double> MeanJointSpeed(const motion::JointPositions& joints);
// scipy.ndimage.gaussian_filter1d(x, sigma, mode='reflect', truncate=truncate), order 0.
std::vector<double> GaussianFilterReflect(const std::vector<double>& x, double sigma,
                                          double truncate);
// Indices i with x[i] < x[i-1] and x[i] < x[i+1] (strict; the ends are never minima).
std::vector<int> StrictLocalMinima(const std::vector<double>& x);

}  // namespace choreo::metrics
