// Seeded random motions for tests: smooth-ish random joint rotations and a wandering root, the
// same on every platform (util::Random, the project's one generator).
#pragma once

#include <cstdint>

#include "core/motion/motion.h"
#include "core/util/random.h"

namespace choreo::testing {

// A random unit quaternion (uniform on the sphere of rotations when max_angle >= pi).
Eigen::Quaterniond RandomRotation(util::Random& rng, double max_angle = 3.14159265358979);
// `frames` frames at 60 fps: each joint turns smoothly between random key rotations.
motion::Motion RandomMotion(int frames, std::uint64_t seed, double max_angle = 1.2);

}  // namespace choreo::testing
