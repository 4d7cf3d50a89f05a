#include "tests/support/random_motion.h"

#include <cmath>

namespace choreo::testing {

Eigen::Quaterniond RandomRotation(util::Random& rng, double max_angle) {
  Eigen::Vector3d axis;
  do {
    axis = Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
  } while (axis.norm() < 1e-3 || axis.norm() > 1.0);
  return Eigen::Quaterniond(Eigen::AngleAxisd(rng.Uniform(0, max_angle), axis.normalized()));
}

motion::Motion RandomMotion(int frames, std::uint64_t seed, double max_angle) {
  util::Random rng(seed);
  motion::Motion m;
  m.Resize(frames);
  constexpr int kKeyEvery = 15;
  for (int j = 0; j < motion::kJointCount; ++j) {
    Eigen::Quaterniond from = RandomRotation(rng, max_angle), to = RandomRotation(rng, max_angle);
    for (int f = 0; f < frames; ++f) {
      if (f % kKeyEvery == 0 && f > 0) from = to, to = RandomRotation(rng, max_angle);
      const double t = double(f % kKeyEvery) / kKeyEvery;
      m.Rotation(f, j) = from.slerp(t, to);
    }
  }
  Eigen::Vector3d root(rng.Uniform(-1, 1), rng.Uniform(0.8, 1.0), rng.Uniform(-1, 1));
  for (int f = 0; f < frames; ++f) {
    root += Eigen::Vector3d(rng.Uniform(-0.01, 0.01), rng.Uniform(-0.005, 0.005),
                            rng.Uniform(-0.01, 0.01));
    m.root_positions[f] = root;
  }
  return m;
}

}  // namespace choreo::testing
