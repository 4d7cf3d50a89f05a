// Keyframed animation channels in beat time. Between two keys a value follows an ease curve whose
// velocity is zero at both keys, so every key is a momentary stop of that channel: the dancer's
// accents land on the keys, and moves put their keys on the beats. A key's sharpness > 1 holds
// longer around the keys and moves faster between them (a "hit"), as in popping or krump; the
// curve stays symmetric, so the stop is still exactly on the key.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace choreo::synth {

// u^p / (u^p + (1-u)^p) with p = 2 sharpness, for u in [0, 1]: 0 -> 0, 1 -> 1, zero slope at
// both ends, symmetric about u = 1/2.
double Ease(double u, double sharpness = 1.0);

struct Key {
  double beat = 0.0;
  double value = 0.0;
  double sharpness = 1.0;  // of the segment that ends at this key, >= 1
};

// One scalar channel. Before the first key and after the last it holds their values.
class Track {
 public:
  // Adds a key; a key at the same beat as an existing one replaces it.
  void Add(double beat, double value, double sharpness = 1.0);
  // Sets the value of the key at `beat`, keeping its sharpness (adds a key if there is none).
  void SetValue(double beat, double value);
  double At(double beat) const;
  bool empty() const { return keys_.empty(); }
  const std::vector<Key>& keys() const { return keys_; }

 private:
  std::vector<Key> keys_;
};

// Which point of a foot on the floor stays where it is while the foot turns: the ball (the toe
// joint; the heel rises) or the heel (the toes rise).
enum class FootContact { kBall, kHeel };

// Where a foot's ball (the toe joint) is at a key, in world coordinates (x, height above the
// floor, z), and how the foot is turned (yaw about the vertical, pitch > 0 rises onto the ball of
// the foot or points the toes).
struct FootKey {
  double beat = 0.0;
  Eigen::Vector3d toe = Eigen::Vector3d::Zero();
  double yaw = 0.0;    // radians
  double pitch = 0.0;  // radians
  double lift = 0.0;   // arc height (metres) of the swing that ends at this key
  double sharpness = 1.0;
  // A turn on the floor that ends at this key (equal lifts of 0) pivots about this point. A heel
  // swivel's key comes from FootTrack::HeelSwivel, which keeps the heel where it was.
  FootContact contact = FootContact::kBall;
};

struct FootState {
  Eigen::Vector3d toe = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  double pitch = 0.0;    // a heel swivel lifts the toes: pitch < 0
  bool planted = false;  // on the floor, its contact point not moving
  FootContact contact = FootContact::kBall;
  // Height of the foot's lowest point above the floor: 0 when planted (a heel swivel's toes are
  // up, but its heel is down).
  double Height() const { return planted ? 0.0 : toe.y(); }
};

// The path of one foot: planted between equal keys, swinging between different ones. A swing
// rises by lift * sin^2(pi u) and travels horizontally only in its middle 60%, so the foot leaves
// and meets the floor vertically: no sliding. A turn on the floor works the same way about its
// contact point: a ball pivot raises the heel (kPivotHeelRaise * sin^2(pi u)) and a heel swivel
// the toes (kSwivelToeLift * sin^2), and the foot turns only in the middle 60%, so no point of
// it turns while on the floor except the one it pivots on.
inline constexpr double kPivotHeelRaise = 0.35;  // radians, at the middle of a ball pivot
inline constexpr double kSwivelToeLift = 0.4;    // radians, at the middle of a heel swivel

class FootTrack {
 public:
  // The vector from the heel to the ball of this foot, flat and unturned (foot frame).
  void SetHeelToBall(const Eigen::Vector3d& heel_to_ball) { heel_to_ball_ = heel_to_ball; }
  void Add(const FootKey& key);

  FootState At(double beat) const;
  // True if the foot stands planted and unturned from `from` to `to`: no key in between and the
  // segment around them is a hold on the floor.
  bool StillBetween(double from, double to) const;
  // A swing added to a track that has keys after it: the foot leaves where it stands at `from`,
  // passes through `path` (a kick's peak, ...) and lands on its last key, and every later key
  // that kept it where it stood (holds and pivots in place, up to its next swing) keeps it on
  // the landing spot instead, so that nothing slides it back. Requires a non-empty path,
  // ascending beats and StillBetween(from, path.back().beat).
  void InsertSwing(double from, const std::vector<FootKey>& path);
  // As InsertSwing, but the foot stays on the floor and turns about `contact` from `from` to `to`
  // to face `yaw`: about the ball it stays where it is; about the heel it comes down where that
  // puts it (a twist, a heel-toe swivel).
  void InsertTurn(double from, double to, double yaw, FootContact contact);
  const FootKey& Last() const { return keys_.back(); }
  bool empty() const { return keys_.empty(); }
  const std::vector<FootKey>& keys() const { return keys_; }

 private:
  FootState TurnAt(const FootKey& a, const FootKey& b, double u) const;
  Eigen::Vector3d HeelOf(const FootKey& key) const;

  std::vector<FootKey> keys_;
  Eigen::Vector3d heel_to_ball_ = Eigen::Vector3d(0.0, 0.0, 0.17);
};

}  // namespace choreo::synth
