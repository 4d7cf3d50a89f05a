#include "synth/keyframes.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace choreo::synth {
namespace {

constexpr double kLiftShare = 0.2;  // of a swing spent lifting off and setting down

template <typename K>
std::size_t SegmentEnd(const std::vector<K>& keys, double beat) {
  // First key with key.beat > beat.
  return static_cast<std::size_t>(
      std::upper_bound(keys.begin(), keys.end(), beat,
                       [](double b, const K& k) { return b < k.beat; }) -
      keys.begin());
}

template <typename K>
void InsertKey(std::vector<K>& keys, const K& key) {
  auto it = std::lower_bound(keys.begin(), keys.end(), key.beat,
                             [](const K& k, double b) { return k.beat < b; });
  if (it != keys.end() && it->beat == key.beat) {
    *it = key;
  } else {
    keys.insert(it, key);
  }
}

}  // namespace

double Ease(double u, double sharpness) {
  u = std::clamp(u, 0.0, 1.0);
  // u^p / (u^p + (1-u)^p): symmetric about the middle, so a segment's speed peaks halfway
  // between its keys and the stops stay exactly on the keys; p = 2 is close to smoothstep,
  // larger p holds longer around each key and moves faster in between (a hit).
  const double p = 2.0 * std::max(1.0, sharpness);
  const double a = std::pow(u, p), b = std::pow(1.0 - u, p);
  return a / (a + b);
}

void Track::Add(double beat, double value, double sharpness) {
  InsertKey(keys_, Key{beat, value, sharpness});
}

void Track::SetValue(double beat, double value) {
  for (Key& k : keys_) {
    if (k.beat == beat) {
      k.value = value;
      return;
    }
  }
  Add(beat, value);
}

double Track::At(double beat) const {
  if (keys_.empty()) return 0.0;
  const std::size_t end = SegmentEnd(keys_, beat);
  if (end == 0) return keys_.front().value;
  if (end == keys_.size()) return keys_.back().value;
  const Key& a = keys_[end - 1];
  const Key& b = keys_[end];
  const double u = (beat - a.beat) / (b.beat - a.beat);
  return a.value + (b.value - a.value) * Ease(u, b.sharpness);
}

void FootTrack::Add(const FootKey& key) {
  InsertKey(keys_, key);
}

bool FootTrack::StillBetween(double from, double to) const {
  if (keys_.empty()) return false;
  const std::size_t end = SegmentEnd(keys_, from);
  if (end == 0) return false;
  const FootKey& a = keys_[end - 1];
  if (a.toe.y() > 0.0) return false;
  if (end == keys_.size()) return true;
  const FootKey& b = keys_[end];
  return b.beat >= to && b.toe == a.toe && b.lift == 0.0 && b.yaw == a.yaw && b.pitch == a.pitch;
}

void FootTrack::InsertSwing(double from, const std::vector<FootKey>& path) {
  const FootKey& landing = path.back();
  const std::size_t end = SegmentEnd(keys_, from);
  FootKey hold = keys_[end - 1];
  const Eigen::Vector3d stood = hold.toe;
  const double yaw = hold.yaw;
  if (hold.beat < from) {  // a key at `from` (the end of an earlier swing) stays as it is
    hold.beat = from, hold.lift = 0.0, hold.sharpness = 1.0, hold.contact = FootContact::kBall;
    InsertKey(keys_, hold);
  }
  for (const FootKey& key : path) InsertKey(keys_, key);
  for (std::size_t i = SegmentEnd(keys_, landing.beat); i < keys_.size(); ++i) {
    FootKey& k = keys_[i];
    if (k.toe != stood || k.lift != 0.0) break;  // the next swing starts from the landing spot
    k.toe = landing.toe;
    if (k.yaw == yaw) k.yaw = landing.yaw;
  }
}

Eigen::Vector3d FootTrack::HeelOf(const FootKey& key) const {
  return key.toe - Eigen::AngleAxisd(key.yaw, Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(key.pitch, Eigen::Vector3d::UnitX()) * heel_to_ball_;
}

void FootTrack::InsertTurn(double from, double to, double yaw, FootContact contact) {
  FootKey key = keys_[SegmentEnd(keys_, from) - 1];
  const Eigen::Vector3d heel = HeelOf(key);
  key.beat = to, key.yaw = yaw, key.lift = 0.0, key.sharpness = 1.0, key.contact = contact;
  if (contact == FootContact::kHeel) {
    key.pitch = 0.0;
    key.toe = heel + Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) * heel_to_ball_;
    key.toe.y() = 0.0;
  }
  InsertSwing(from, {key});
}

FootState FootTrack::TurnAt(const FootKey& a, const FootKey& b, double u) const {
  FootState s;
  s.planted = a.toe.y() <= 0.0;
  s.contact = b.contact;
  const double e = Ease(u, b.sharpness);
  // Turning on the floor, the foot first rolls onto its contact point, turns in the middle of
  // the segment and rolls back last, like a swing's lift: no other point of it turns on the floor.
  const bool turning = b.yaw != a.yaw && s.planted;
  const double turn = turning ? Ease((u - kLiftShare) / (1.0 - 2.0 * kLiftShare), b.sharpness) : e;
  s.yaw = a.yaw + (b.yaw - a.yaw) * turn;
  const double arc = turning ? std::pow(std::sin(M_PI * std::clamp(u, 0.0, 1.0)), 2) : 0.0;
  s.pitch = a.pitch + (b.pitch - a.pitch) * e;
  if (b.contact == FootContact::kBall) {
    s.toe = a.toe;
    s.pitch += kPivotHeelRaise * arc;
    return s;
  }
  const auto rotation = [](double yaw, double pitch) {
    return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX());
  };
  s.pitch -= kSwivelToeLift * arc;
  s.toe = HeelOf(a) + rotation(s.yaw, s.pitch) * heel_to_ball_;
  return s;
}

FootState FootTrack::At(double beat) const {
  FootState s;
  if (keys_.empty()) return s;
  const std::size_t end = SegmentEnd(keys_, beat);
  if (end == 0 || end == keys_.size()) {
    const FootKey& k = end == 0 ? keys_.front() : keys_.back();
    s.toe = k.toe, s.yaw = k.yaw, s.pitch = k.pitch;
    s.planted = k.toe.y() <= 0.0;
    return s;
  }
  const FootKey& a = keys_[end - 1];
  const FootKey& b = keys_[end];
  const double u = (beat - a.beat) / (b.beat - a.beat);
  const double e = Ease(u, b.sharpness);
  const bool on_floor = a.toe.y() <= 0.0 && b.toe.y() <= 0.0 && b.lift == 0.0;
  if ((a.toe == b.toe && b.lift == 0.0) || (on_floor && b.contact == FootContact::kHeel))
    return TurnAt(a, b, u);
  s.yaw = a.yaw + (b.yaw - a.yaw) * e;
  s.pitch = a.pitch + (b.pitch - a.pitch) * e;
  // The foot first rises, travels in the middle of the swing and comes down last, so it is
  // never moving sideways while (nearly) on the floor; sin^2 gives zero vertical speed at both
  // ends, so the step's accent is a stop.
  const double travel = Ease((u - kLiftShare) / (1.0 - 2.0 * kLiftShare), b.sharpness);
  const double arc = std::sin(M_PI * std::clamp(u, 0.0, 1.0));
  s.toe.x() = a.toe.x() + (b.toe.x() - a.toe.x()) * travel;
  s.toe.z() = a.toe.z() + (b.toe.z() - a.toe.z()) * travel;
  s.toe.y() = a.toe.y() + (b.toe.y() - a.toe.y()) * e + b.lift * arc * arc;
  s.planted = false;
  return s;
}

}  // namespace choreo::synth
