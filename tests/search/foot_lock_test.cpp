// Foot locking on a synthetic dance whose feet stand exactly still while planted: the same dance
// pushed across the floor at 0.1 m/s (as the leash and inertialization push a generated one)
// slides both feet; locked, every planted ankle stays put, the legs still reach, and PFC falls
// back to zero.
#include "search/foot_lock.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/metrics/pfc.h"
#include "core/motion/forward_kinematics.h"
#include "core/motion/skeleton.h"
#include "synth/dance_synthesizer.h"

namespace choreo::search {
namespace {

motion::Motion SyntheticDance(int style) {
  synth::DanceSpec spec;
  spec.style = style;
  spec.seconds = 8.0;
  for (double t = 0.25; t < spec.seconds + 1.0; t += 0.5) spec.beat_times.push_back(t);
  spec.seed = 11 + style;
  return synth::SynthesizeDance(spec).motion;
}

// The dance moved sideways at `speed` m/s from frame `from` on (the whole body, feet included).
motion::Motion Pushed(motion::Motion m, double speed, int from) {
  for (int f = from; f < m.FrameCount(); ++f) m.root_positions[f].x() += speed * (f - from) / m.fps;
  return m;
}

double Step(const motion::JointPositions& p, int f, int joint) {
  const double* a = p.Frame(f) + 3 * joint;
  const double* b = p.Frame(f - 1) + 3 * joint;
  return std::hypot(a[0] - b[0], a[2] - b[2]);
}

TEST(FootLock, PlantedFeetStayPutWhileTheBodyIsPushed) {
  for (int style : {0, 5, 8}) {
    const motion::Motion dance = SyntheticDance(style);
    const motion::Motion pushed = Pushed(dance, 0.1, 60);
    motion::Motion locked = pushed;
    LockFeet(dance, FootLockSettings{}, &locked);

    const motion::JointPositions before = motion::ForwardKinematics(dance);
    const motion::JointPositions after = motion::ForwardKinematics(locked);
    int planted = 0, held = 0;
    for (int f = 62; f < dance.FrameCount(); ++f) {
      for (int ankle : {motion::kLeftAnkle, motion::kRightAnkle}) {
        const int toe = ankle == motion::kLeftAnkle ? motion::kLeftToes : motion::kRightToes;
        for (int point : {toe, ankle}) {  // the ball it stands on, or the heel
          const bool still = Step(before, f, point) < 1e-6 && Step(before, f - 1, point) < 1e-6;
          if (!still || before.Frame(f)[3 * point + 1] > 0.05) continue;
          ++planted;
          if (Step(after, f, point) < 1e-4) ++held;  // 0.1 mm a frame; pushed: 1.7 mm
          break;
        }
      }
    }
    ASSERT_GT(planted, 300) << "style " << style;
    EXPECT_GT(held, 0.97 * planted) << "style " << style << ": " << held << " of " << planted;
    EXPECT_LT(metrics::PhysicalFootContact(after, 60.0),
              0.1 * metrics::PhysicalFootContact(motion::ForwardKinematics(pushed), 60.0))
        << "style " << style;
    // The root, the torso and the arms are not touched; before the push nothing is.
    for (int f = 0; f < dance.FrameCount(); ++f) {
      EXPECT_EQ(locked.root_positions[f], pushed.root_positions[f]);
      for (int j : {motion::kRoot, motion::kSpine, motion::kHead, motion::kLeftElbow})
        EXPECT_EQ(locked.Rotation(f, j).coeffs(), pushed.Rotation(f, j).coeffs());
    }
    for (int f = 0; f < 60; ++f)
      for (int j = 0; j < motion::kJointCount; ++j)
        ASSERT_EQ(locked.Rotation(f, j).coeffs(), pushed.Rotation(f, j).coeffs()) << f;
  }
}

TEST(FootLock, TheFootKeepsItsGlobalRotationAndTheKneeBendsWhereItBent) {
  const motion::Motion dance = SyntheticDance(3);
  motion::Motion locked = Pushed(dance, 0.1, 0);
  const motion::Motion pushed = locked;
  LockFeet(dance, FootLockSettings{}, &locked);
  for (int f = 0; f < dance.FrameCount(); ++f) {
    for (int s = 0; s < 2; ++s) {
      const int hip = s == 0 ? motion::kLeftHip : motion::kRightHip;
      const int knee = s == 0 ? motion::kLeftKnee : motion::kRightKnee;
      const int ankle = s == 0 ? motion::kLeftAnkle : motion::kRightAnkle;
      const auto global = [&](const motion::Motion& m, int last) {
        Eigen::Quaterniond q = m.Rotation(f, motion::kRoot) * m.Rotation(f, hip);
        if (last != hip) q = q * m.Rotation(f, knee);
        if (last == ankle) q = q * m.Rotation(f, ankle);
        return q;
      };
      EXPECT_GT(std::abs(global(locked, ankle).dot(global(pushed, ankle))), 1.0 - 1e-9) << f;
      // The knee stays a knee: it bends in the plane of the leg, within a few degrees of its
      // own hinge (pushed 0.1 m/s, as the floor leash at half its pull).
      const Eigen::Vector3d before = (pushed.Rotation(f, knee) * Eigen::Vector3d::UnitY());
      const Eigen::Vector3d after = (locked.Rotation(f, knee) * Eigen::Vector3d::UnitY());
      EXPECT_LT(std::abs(after.x() - before.x()), 0.1) << f;  // under 6 degrees of twist
    }
  }
}

TEST(FootLock, OffChangesNothingAndBadSettingsNameTheirOption) {
  const motion::Motion dance = SyntheticDance(1);
  motion::Motion locked = Pushed(dance, 0.2, 0);
  const motion::Motion pushed = locked;
  FootLockSettings off;
  off.enabled = false;
  LockFeet(dance, off, &locked);
  for (int f = 0; f < dance.FrameCount(); ++f)
    for (int j = 0; j < motion::kJointCount; ++j)
      ASSERT_EQ(locked.Rotation(f, j).coeffs(), pushed.Rotation(f, j).coeffs());
  const auto message = [](const FootLockSettings& s) {
    try {
      s.Validate();
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kUsage);
      return std::string(e.what());
    }
    return std::string();
  };
  FootLockSettings s;
  s.max_speed = 0;
  EXPECT_NE(message(s).find("--foot-lock-speed"), std::string::npos);
  s = {}, s.max_height = -1;
  EXPECT_NE(message(s).find("--foot-lock-height"), std::string::npos);
  s = {}, s.release_frames = 0;
  EXPECT_NE(message(s).find("--foot-lock-release"), std::string::npos);
}

}  // namespace
}  // namespace choreo::search
