// The dance move vocabulary: steps, bounces, arm waves, turns, kicks, stomps, balances, ... Each
// move spans a few beats and keys a Pose on every one of its beats (so every beat is an accent)
// and moves the feet between planted positions. Moves are written leading with the right side;
// MoveContext mirrors them when asked. Which moves a style uses is in dance_style.h.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string_view>
#include <vector>

#include "core/util/random.h"
#include "synth/dance_pose.h"
#include "synth/dance_style.h"
#include "synth/keyframes.h"
#include "synth/leg_ik.h"

namespace choreo::synth {

// Everything the keyframes of one dance live in.
struct DanceTracks {
  std::array<Track, kPoseChannels> pose;  // ToChannels() order
  Track groove;                           // extra pelvis sink, keyed per beat
  Track hop;                              // metres the whole body is off the floor
  std::array<FootTrack, 2> feet;          // Side order
};

// Where a move starts: its frame (the dancer's centre on the floor and facing) and the beat.
struct MoveFrame {
  double start_beat = 0.0;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // world x, z
  double heading_deg = 0.0;
  bool mirrored = false;
};

class MoveContext {
 public:
  MoveContext(DanceTracks& tracks, const MoveFrame& frame, const DanceStyle& style,
              const Dancer& dancer, int beats, util::Random& random);

  int beats() const { return beats_; }
  // Amplitude of this move: the style's energy times the dancer's, with a little variation.
  double Energy() const { return energy_; }
  double StanceWidth() const;
  util::Random& random() { return random_; }

  // The style's resting pose with this dancer's arm carriage.
  Pose Neutral() const;
  // `target` with its amplitudes (everything but heading and weight) scaled by Energy() about
  // the neutral pose.
  Pose Energized(const Pose& target) const;

  // Keys `pose` at beat `beat` of the move (1..beats). `sharpness` multiplies the style's;
  // `groove` scales the style's sink on this beat.
  void Key(int beat, const Pose& pose, double sharpness = 1.0, double groove = 1.0);
  // Foot `side` swings from where it is at beat `from` to `toe` (move-local x, z; x = the
  // dancer's left, z = forward) at beat `to`, facing `yaw_deg` (move-local), lifted `lift` m.
  void Step(Side side, double from, double to, const Eigen::Vector2d& toe, double lift = 0.06,
            double yaw_deg = 0.0, double pitch_deg = 0.0, double sharpness = 1.0);
  // As Step, but into a move that is already keyed (FootTrack::InsertSwing): the foot must stand
  // still from `from` to `to`.
  void InsertStep(Side side, double from, double to, const Eigen::Vector2d& toe, double lift);
  // Foot `side` swings up to `peak` (move-local x, height, z) at beat `at`, toes pointed by
  // `pitch_deg`, and comes down on `land` at `to`.
  void Kick(Side side, double from, double at, double to, const Eigen::Vector3d& peak,
            double pitch_deg, const Eigen::Vector2d& land);
  // As Kick, but into a move that is already keyed, as InsertStep.
  void InsertKick(Side side, double from, double at, double to, const Eigen::Vector3d& peak,
                  double pitch_deg, const Eigen::Vector2d& land);
  // The planted foot `side`, standing still from `from` to `to` in a move that is already keyed,
  // turns about `contact` to face `yaw_deg` (move-local; FootTrack::InsertTurn).
  void InsertTurn(Side side, double from, double to, double yaw_deg, FootContact contact);
  // How far (degrees, move-local) the foot `side` is turned from where Home faces.
  double TurnedOut(Side side) const;
  // The planted foot `side` turns about its toe to face `yaw_deg` and rises by `pitch_deg`.
  void Pivot(Side side, double from, double to, double yaw_deg, double pitch_deg = 0.0);
  // The whole body leaves the floor at `from`, is `height` m up at `peak`, lands at `to`.
  void Hop(double from, double peak, double to, double height);

  // Home position of the toe of `side` when facing `heading_deg` (move-local).
  Eigen::Vector2d Home(Side side, double heading_deg = 0.0) const;

 private:
  Side Actual(Side side) const;
  Eigen::Vector3d World(const Eigen::Vector2d& local, double height) const;
  double FootYaw(Side actual, double local_yaw_deg) const;
  void HoldFoot(Side actual, double beat);
  // The peak and the landing of a kick of the foot `actual`.
  std::vector<FootKey> KickKeys(Side actual, double at, double to, const Eigen::Vector3d& peak,
                                double pitch_deg, const Eigen::Vector2d& land) const;
  double Beat(double move_beat) const { return frame_.start_beat + move_beat; }
  double Sharp(double factor) const;

  DanceTracks& tracks_;
  MoveFrame frame_;
  const DanceStyle& style_;
  const Dancer& dancer_;
  int beats_;
  util::Random& random_;
  double energy_;
  double level_;  // metres the whole move sits lower
};

using MoveBuilder = void (*)(MoveContext& context);

struct MoveSpec {
  std::string_view name;
  int beats;        // 2 or 4 (4/4 styles), 3 or 6 (3/4)
  double travel_x;  // sideways travel of the right-leading version, metres (+ = left)
  bool alternates;  // already does both sides (right, then left): repeat it unmirrored
  MoveBuilder build;
};

const std::vector<MoveSpec>& Moves();
const MoveSpec* FindMove(std::string_view name);

}  // namespace choreo::synth
