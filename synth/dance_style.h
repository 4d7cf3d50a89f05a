// The dance side of each style: how a dancer of that genre stands and moves (stance, knee bend,
// bounce, torso lean, arm carriage, how sharp the accents are) and the vocabulary of moves they
// draw from, with weights. DanceStyles()[i] belongs to MusicStyles()[i], so the music's style
// predicts the dance's style, as in AIST++ where each genre has its own music.
#pragma once

#include <string_view>
#include <utility>
#include <vector>

#include "core/util/random.h"
#include "synth/dance_pose.h"

namespace choreo::synth {

// Degrees added to an Arm's raise, forward and elbow.
struct ArmBias {
  double raise = 0.0, forward = 0.0, elbow = 0.0;
};

struct DanceStyle {
  std::string_view genre;     // "gBR"
  double stance_width = 0.3;  // metres between the ankles
  double turnout_deg = 0.0;   // feet turned out (ballet: a lot)
  double drop = 0.04;         // resting knee bend: metres the pelvis sits below standing
  double groove = 0.02;       // extra sink on every beat (negative: rise on the beat)
  double level_range = 0.18;  // each move sits up to this much lower (metres)
  double lean_deg = 0.0;      // resting forward lean of the torso
  Arm arm;                    // resting arm carriage (mirrored for the right arm)
  ArmBias arm_bias;           // added to both arms of every pose: the style's way of holding them
  double arm_flow = 35.0;     // degrees each arm key wanders at random (elbow: 1.5 times)
  double torso_flow = 0.0;    // degrees each key's spine bend, twist, tilt wander (neck: 1.5x)
  double energy = 1.0;        // scales every move's amplitudes
  double sharpness = 1.0;     // easing exponent into the beat: 1 smooth, 2-3 hits
  // Footwork between the moves' own steps: on a beat where both feet stand still, the
  // unweighted foot steps with this probability, lifted step_lift metres, moving the dancer up
  // to `stride` metres along its path across the floor.
  double step_share = 1.0;
  double step_lift = 0.09;
  double stride = 0.2;
  double step_reach = 0.15;  // metres a step may land away from home (out, forward or back)
  // Of the other beats, the share in which the free foot swivels on its heel, toes up, out or in
  // by up to swivel_deg (twists, heel-toe swivels), or back to where it faces.
  double swivel_share = 0.0;
  double swivel_deg = 30.0;
  // Of the steps, the share that are a quick ball change: the free foot steps, and right after
  // it lands the other foot steps after it, two weight changes on one beat (shuffles,
  // kick-ball-changes, pas de bourree).
  double quick_share = 0.0;
  // Of those steps, the share in which the free foot first kicks up and out in front, about
  // kick_height metres high (flicks, kick-ball-changes, battements).
  double kick_share = 0.0;
  double kick_height = 0.3;
  std::vector<std::pair<std::string_view, double>> moves;  // vocabulary (name, weight)
  std::vector<std::string_view> basic_moves;               // what a basic (sBM) dance repeats

  // The resting pose of this style (both arms in `arm`).
  Pose Neutral() const;
};

// Indexed like MusicStyles().
const std::vector<DanceStyle>& DanceStyles();

// A dancer's personal way of moving: the same choreography looks different on each of them.
struct Dancer {
  int id = 1;                // AIST++ dNN, 1..30
  double amplitude = 1.0;    // scales move amplitudes
  double sharpness = 1.0;    // scales easing exponents
  double width = 1.0;        // scales the stance width
  double arm_raise = 0.0;    // degrees added to the resting arm elevation
  double smpl_scaling = 93;  // the AIST++ smpl_scaling of this dancer's recordings
};
Dancer MakeDancer(int id);

}  // namespace choreo::synth
