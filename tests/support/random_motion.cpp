#include "tests/support/random_motion.h"

#include <cmath>

namespace choreo::testing {

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

Eigen::Quaterniond RandomRotation(std::mt19937_64& rng, double max_angle) {
  Eigen::Vector3d axis;
  do {
    axis = Eigen::Vector3d(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
  } while (axis.norm() < 1e-3 || axis.norm() > 1.0);
  return Eigen::Quaterniond(Eigen::AngleAxisd(Uniform(rng, 0, max_angle), axis.normalized()));
}

motion::Motion RandomMotion(int frames, std::uint64_t seed, double max_angle) {
  std::mt19937_64 rng(seed);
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
  Eigen::Vector3d root(Uniform(rng, -1, 1), Uniform(rng, 0.8, 1.0), Uniform(rng, -1, 1));
  for (int f = 0; f < frames; ++f) {
    root += Eigen::Vector3d(Uniform(rng, -0.01, 0.01), Uniform(rng, -0.005, 0.005),
                            Uniform(rng, -0.01, 0.01));
    m.root_positions[f] = root;
  }
  return m;
}

}  // namespace choreo::testing
