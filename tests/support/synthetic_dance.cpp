#include "tests/support/synthetic_dance.h"

#include <cmath>

#include "core/motion/rotation.h"

namespace choreo::testing {

motion::Motion SyntheticDance(int frames, double fps, double beat_seconds) {
  using namespace motion;
  constexpr double kTwoPi = 6.283185307179586;
  Motion m;
  m.fps = fps;
  m.Resize(frames);
  for (int f = 0; f < frames; ++f) {
    const double t = f / fps;
    const double beat = kTwoPi * t / beat_seconds;
    const double turn = 0.35 * t;  // radians per second around a 1 m circle
    m.root_positions[f] = Eigen::Vector3d(std::cos(turn), 0.92 + 0.04 * std::cos(beat),
                                          std::sin(turn));
    auto set = [&](int joint, double x, double y, double z) {
      m.Rotation(f, joint) = QuaternionFromAxisAngle(Eigen::Vector3d(x, y, z));
    };
    set(kRoot, 0, -turn, 0);
    set(kLeftHip, 0.45 * std::sin(beat / 2), 0, 0.1);
    set(kRightHip, -0.45 * std::sin(beat / 2), 0, -0.1);
    set(kLeftKnee, 0.3 + 0.3 * std::sin(beat / 2 + 1.0), 0, 0);
    set(kRightKnee, 0.3 - 0.3 * std::sin(beat / 2 + 1.0), 0, 0);
    set(kSpine, 0, 0.3 * std::sin(beat / 4), 0);
    set(kLeftShoulder, 0, 0.3 * std::sin(beat / 2), -0.9 + 0.7 * std::sin(beat / 4));
    set(kRightShoulder, 0, -0.3 * std::sin(beat / 2), 0.9 - 0.7 * std::cos(beat / 4));
    set(kLeftElbow, 0, -0.9 - 0.6 * std::sin(beat / 2), 0);
    set(kRightElbow, 0, 0.9 + 0.6 * std::cos(beat / 2), 0);
    set(kNeck, 0.15 * std::sin(beat), 0, 0);
  }
  return m;
}

}  // namespace choreo::testing
