// Seeded random motions for tests: smooth-ish random joint rotations and a wandering root, the
// same on every platform (std::mt19937_64 with choreo's own uniform mapping).
#pragma once

#include <cstdint>
#include <random>

#include "core/motion/motion.h"

namespace choreo::testing {

// Uniform in [lo, hi) from the top 53 bits.
double Uniform(std::mt19937_64& rng, double lo = 0.0, double hi = 1.0);
// A random unit quaternion (uniform on the sphere of rotations when max_angle >= pi).
Eigen::Quaterniond RandomRotation(std::mt19937_64& rng, double max_angle = 3.14159265358979);
// `frames` frames at 60 fps: each joint turns smoothly between random key rotations.
motion::Motion RandomMotion(int frames, std::uint64_t seed, double max_angle = 1.2);

}  // namespace choreo::testing
