#include "search/foot_lock.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/error.h"
#include "core/motion/forward_kinematics.h"
#include "core/motion/skeleton.h"

namespace choreo::search {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector2d;
using Eigen::Vector3d;

struct Leg {
  int hip, knee, ankle, toe;
};
constexpr Leg kLegs[2] = {
    {motion::kLeftHip, motion::kLeftKnee, motion::kLeftAnkle, motion::kLeftToes},
    {motion::kRightHip, motion::kRightKnee, motion::kRightAnkle, motion::kRightToes}};

double HorizontalStep(const Vector3d& a, const Vector3d& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

// Per frame, the joint of `leg` the foot stands on in the motion with positions `p` (its ball, or
// its ankle when it stands on the heel), or -1 when it is not planted.
std::vector<int> ContactJoints(const motion::JointPositions& p, int frames, double fps,
                               const Leg& leg, const FootLockSettings& s) {
  const auto at = [&](int f, int j) { return p.At(f, j); };
  std::vector<double> lowest(frames);
  for (int f = 0; f < frames; ++f) {
    lowest[f] = std::numeric_limits<double>::infinity();
    for (const Leg& l : kLegs)
      lowest[f] = std::min({lowest[f], at(f, l.ankle).y(), at(f, l.toe).y()});
  }
  const int window = std::max(1, static_cast<int>(std::lround(fps)));  // a second either side
  const double max_step = s.max_speed / fps;
  std::vector<int> contact(frames, -1);
  for (int f = 0; f < frames; ++f) {
    double floor = lowest[f];
    for (int g = std::max(0, f - window); g <= std::min(frames - 1, f + window); ++g)
      floor = std::min(floor, lowest[g]);
    const int g = f > 0 ? f - 1 : std::min(1, frames - 1);
    for (int joint : {leg.toe, leg.ankle}) {
      const bool still = HorizontalStep(at(f, joint), at(g, joint)) < max_step;
      if (still && at(f, joint).y() - floor < s.max_height) {
        contact[f] = joint;
        break;
      }
    }
  }
  return contact;
}

// The horizontal offset each frame's leg needs: while the foot is planted, its contact point
// moves as it does in the assembled dance (there: still, or the capture's jitter), whatever the
// output does around it; after it lifts, that offset fades out smoothly.
std::vector<Vector2d> PinOffsets(const motion::JointPositions& assembled,
                                 const motion::JointPositions& output,
                                 const std::vector<int>& contact, int release) {
  const auto xz = [](const motion::JointPositions& p, int f, int joint) {
    const Vector3d v = p.At(f, joint);
    return Vector2d(v.x(), v.z());
  };
  std::vector<Vector2d> offsets(contact.size(), Vector2d::Zero());
  Vector2d offset = Vector2d::Zero(), released = Vector2d::Zero();
  int since_release = release;
  for (int f = 1; f < static_cast<int>(contact.size()); ++f) {
    const int joint = contact[f];
    if (joint >= 0 && (contact[f - 1] >= 0 || since_release < release)) {
      offset += (xz(assembled, f, joint) - xz(assembled, f - 1, joint)) -
                (xz(output, f, joint) - xz(output, f - 1, joint));
      since_release = -1;
    } else if (joint < 0) {
      if (since_release < 0) released = offset, since_release = 0;
      since_release = std::min(since_release + 1, release);
      const double u = double(since_release) / release;
      offset = released * (1.0 - u * u * (3.0 - 2.0 * u));  // smoothstep down to 0
    }
    offsets[f] = offset;
  }
  return offsets;
}

// Two-bone IK: turns the hip and bends the knee of `leg` at frame `f` so the ankle reaches
// `target` (or as near as the leg reaches), the foot keeping its global rotation.
void ReachWithLeg(const Leg& leg, const Vector3d& target, const motion::JointPositions& joints,
                  motion::Motion* m, int f) {
  Quaterniond* r = &m->Rotation(f, 0);
  const Quaterniond pelvis = r[motion::kRoot];
  const Quaterniond hip = pelvis * r[leg.hip], knee = hip * r[leg.knee], foot = knee * r[leg.ankle];
  const Vector3d a = joints.At(f, leg.hip), b = joints.At(f, leg.knee), c = joints.At(f, leg.ankle);
  const double lab = (b - a).norm(), lcb = (c - b).norm();
  const double lat = std::clamp((target - a).norm(), 1e-6, lab + lcb - 1e-6);
  const auto angle = [](const Vector3d& u, const Vector3d& v) {
    return std::acos(std::clamp(u.normalized().dot(v.normalized()), -1.0, 1.0));
  };
  const double ac_ab_0 = angle(c - a, b - a), ba_bc_0 = angle(a - b, c - b);
  const double ac_at_0 = angle(c - a, target - a);
  const double ac_ab_1 =
      std::acos(std::clamp((lcb * lcb - lab * lab - lat * lat) / (-2.0 * lab * lat), -1.0, 1.0));
  const double ba_bc_1 =
      std::acos(std::clamp((lat * lat - lab * lab - lcb * lcb) / (-2.0 * lab * lcb), -1.0, 1.0));
  Vector3d bend_axis = (c - a).cross(b - a);                         // normal of the leg's plane
  if (bend_axis.norm() < 1e-9) bend_axis = hip * Vector3d::UnitX();  // straight leg: the hinge
  bend_axis.normalize();
  Vector3d swing_axis = (c - a).cross(target - a);
  const Quaterniond thigh_turn(Eigen::AngleAxisd(ac_ab_1 - ac_ab_0, bend_axis));
  const Quaterniond knee_bend(Eigen::AngleAxisd(ba_bc_1 - ba_bc_0, bend_axis));
  const Quaterniond swing = swing_axis.norm() < 1e-12
                                ? Quaterniond::Identity()
                                : Quaterniond(Eigen::AngleAxisd(ac_at_0, swing_axis.normalized()));
  const Quaterniond new_hip = swing * thigh_turn * hip;
  const Quaterniond new_knee = swing * thigh_turn * knee_bend * knee;
  r[leg.hip] = (pelvis.conjugate() * new_hip).normalized();
  r[leg.knee] = (hip.conjugate() * knee_bend * knee).normalized();
  r[leg.ankle] = (new_knee.conjugate() * foot).normalized();
}

}  // namespace

void FootLockSettings::Validate() const {
  Require(max_speed > 0 && std::isfinite(max_speed), ErrorKind::kUsage,
          "--foot-lock-speed must be > 0 m/s");
  Require(max_height > 0 && std::isfinite(max_height), ErrorKind::kUsage,
          "--foot-lock-height must be > 0 metres");
  Require(release_frames >= 1, ErrorKind::kUsage, "--foot-lock-release must be >= 1 frame");
}

void LockFeet(const motion::Motion& assembled, const FootLockSettings& settings,
              motion::Motion* motion) {
  const int frames = motion->FrameCount();
  Require(assembled.FrameCount() == frames, ErrorKind::kInternal,
          "foot lock: the assembled dance and the output differ in length");
  if (!settings.enabled || frames < 2) return;
  const motion::JointPositions before = motion::ForwardKinematics(assembled);
  const motion::JointPositions output = motion::ForwardKinematics(*motion);
  for (const Leg& leg : kLegs) {
    const std::vector<int> contact = ContactJoints(before, frames, motion->fps, leg, settings);
    const std::vector<Vector2d> offsets =
        PinOffsets(before, output, contact, settings.release_frames);
    for (int f = 0; f < frames; ++f) {
      if (offsets[f].squaredNorm() < 1e-14) continue;  // untouched frames keep their exact values
      // This leg's joints are not moved by the other leg's IK, so `output` still holds them.
      const Vector3d target =
          output.At(f, leg.ankle) + Vector3d(offsets[f].x(), 0.0, offsets[f].y());
      ReachWithLeg(leg, target, output, motion, f);
    }
  }
}

}  // namespace choreo::search
