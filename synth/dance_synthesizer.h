// The dance synthesizer: a dance of a style to a song's beats, as SMPL motion at 60 fps. It
// chains moves of the style's vocabulary (dance_moves.h) beat by beat, then for every frame
// evaluates the keyed pose, places the pelvis between the feet, solves both legs by inverse
// kinematics so planted feet stay exactly where they are, and lifts or lowers the root (by FK)
// so that the lowest foot joint touches the floor.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "core/motion/motion.h"
#include "synth/dance_style.h"
#include "synth/leg_ik.h"

namespace choreo::synth {

struct DanceSpec {
  int style = 0;                   // index into DanceStyles() (= MusicStyles())
  std::vector<double> beat_times;  // seconds, ascending (at least two)
  int beats_per_bar = 4;
  double seconds = 20.0;  // length of the dance
  bool basic = false;     // AIST++ sBM: repeat one basic move; otherwise sFM, a free mix
  int dancer = 1;         // 1..30
  std::uint64_t seed = 1;
};

struct DanceSettings {
  double fps = 60.0;
  double floor_height = 0.0;  // world y of the floor, metres
  LegIkSettings ik;
};

struct PlacedMove {
  std::string_view name;
  int start_beat = 0;  // index into the song's beats (may run past the last one)
  int beats = 0;
  bool mirrored = false;
};

struct Dance {
  motion::Motion motion;
  std::vector<std::uint8_t> left_contact, right_contact;  // per frame: foot planted on the floor
  std::vector<PlacedMove> moves;
  Dancer dancer;
};

// Throws Error(kInvalidInput) for an unknown style or fewer than two beats.
Dance SynthesizeDance(const DanceSpec& spec, const DanceSettings& settings = {});

// Position of time `t` in beats: k at beat_times[k], linear in between, extrapolated with the
// first and last beat periods outside.
double BeatPosition(const std::vector<double>& beat_times, double t);

}  // namespace choreo::synth
