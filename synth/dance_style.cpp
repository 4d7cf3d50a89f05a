#include "synth/dance_style.h"

namespace choreo::synth {
namespace {

Arm MakeArm(double raise, double forward, double elbow) {
  Arm a;
  a.raise = raise, a.forward = forward, a.elbow = elbow;
  return a;
}

ArmBias Bias(double raise, double forward, double elbow) {
  return {raise, forward, elbow};
}

std::vector<DanceStyle> MakeStyles() {
  std::vector<DanceStyle> s(10);
  // break: toprock on a wide, low stance, kicks, hops; arms guarded.
  s[0].genre = "gBR", s[0].stance_width = 0.38, s[0].turnout_deg = 8, s[0].drop = 0.07;
  s[0].groove = 0.10, s[0].lean_deg = 10, s[0].arm = MakeArm(-65, 20, 50);
  s[0].arm_bias = Bias(5, 5, 15), s[0].energy = 2.3, s[0].sharpness = 1.6;
  s[0].moves = {{"toprock", 3}, {"kick", 2}, {"hop", 0.6}, {"turn", 1}, {"bounce", 1}};
  s[0].basic_moves = {"toprock", "kick"};
  s[0].step_reach = 0.2, s[0].step_lift = 0.16;     // wide toprock steps
  s[0].swivel_share = 0.8, s[0].quick_share = 0.4;  // Indian-step twists, quick toprock
  s[0].torso_flow = 10;  // the chest and head bob and turn with the rock, never quite still
  s[0].kick_share = 0.3, s[0].kick_height = 0.3, s[0].level_range = 0.32;  // get-downs
  // pop: hits and isolations, robot arms, waves; upright, stiff, almost no bounce.
  s[1].genre = "gPO", s[1].stance_width = 0.3, s[1].drop = 0.02, s[1].groove = 0.03;
  s[1].arm = MakeArm(-78, 5, 15), s[1].arm_bias = Bias(-5, -5, -10);
  s[1].energy = 1.81, s[1].sharpness = 2.6;
  s[1].moves = {{"pop", 3}, {"arm_wave", 3}, {"freeze", 1}, {"groove", 0.5}};
  s[1].basic_moves = {"pop", "arm_wave"};
  s[1].step_share = 0.7, s[1].step_lift = 0.1, s[1].arm_flow = 25;  // robot arms hold angles
  s[1].kick_share = 0.1, s[1].kick_height = 0.2;
  s[1].swivel_share = 0.8, s[1].quick_share = 0.2;  // twist-o-flex
  // lock: points, punches, knee lifts, freezes; sharp.
  s[2].genre = "gLO", s[2].stance_width = 0.32, s[2].drop = 0.05, s[2].groove = 0.07;
  s[2].lean_deg = 6, s[2].arm = MakeArm(-68, 15, 40), s[2].arm_bias = Bias(0, 0, 10);
  s[2].energy = 2, s[2].sharpness = 2.2;
  s[2].moves = {{"point", 3}, {"punch", 2}, {"knee_lift", 1}, {"freeze", 1}, {"turn", 0.5}};
  s[2].basic_moves = {"point", "punch"};
  s[2].step_share = 0.7, s[2].step_lift = 0.14, s[2].arm_flow = 40;
  s[2].kick_share = 0.35, s[2].kick_height = 0.35;  // lock kicks
  s[2].swivel_share = 0.7, s[2].quick_share = 0.3;
  // middle hip-hop: the down bounce, grooves, step touches; knees bent.
  s[3].genre = "gMH", s[3].stance_width = 0.3, s[3].turnout_deg = 5, s[3].drop = 0.06;
  s[3].groove = 0.09, s[3].lean_deg = 8, s[3].arm = MakeArm(-72, 20, 40);
  s[3].arm_bias = Bias(-5, 10, 10), s[3].energy = 1.81, s[3].sharpness = 1.2;
  s[3].moves = {{"bounce", 3}, {"groove", 2}, {"step_touch", 1.5}, {"knee_lift", 0.5}};
  s[3].basic_moves = {"bounce", "groove"};
  s[3].step_share = 0.9, s[3].step_lift = 0.14;
  s[3].kick_share = 0.15, s[3].kick_height = 0.25;
  s[3].swivel_share = 0.8, s[3].quick_share = 0.3;
  // LA hip-hop: laid back sways and grooves, arms low and loose.
  s[4].genre = "gLH", s[4].stance_width = 0.28, s[4].turnout_deg = 5, s[4].drop = 0.03;
  s[4].groove = 0.1, s[4].lean_deg = -2, s[4].arm = MakeArm(-80, 10, 20);
  s[4].arm_bias = Bias(-10, 0, -10), s[4].energy = 1.75, s[4].sharpness = 1.1;
  s[4].moves = {{"sway", 2}, {"step_touch", 2}, {"groove", 1}, {"toe_tap", 1}, {"arm_wave", 0.5}};
  s[4].basic_moves = {"step_touch", "sway"};
  s[4].step_share = 0.8, s[4].step_lift = 0.12, s[4].arm_flow = 30;  // laid back
  s[4].kick_share = 0.1, s[4].kick_height = 0.2;
  s[4].swivel_share = 0.8, s[4].quick_share = 0.25;  // heel-toe swivels
  // house: jacking torso, quick footwork; leaning forward, arms forward.
  s[5].genre = "gHO", s[5].stance_width = 0.24, s[5].drop = 0.05, s[5].groove = 0.1;
  s[5].lean_deg = 12, s[5].arm = MakeArm(-62, 25, 55), s[5].arm_bias = Bias(0, 15, 15);
  s[5].energy = 1.81, s[5].sharpness = 1.3;
  s[5].moves = {{"jack", 3}, {"toe_tap", 2}, {"step_touch", 1}, {"knee_lift", 1}, {"turn", 0.5}};
  s[5].basic_moves = {"jack", "toe_tap"};
  s[5].step_lift = 0.08, s[5].stride = 0.26, s[5].arm_flow = 25;  // low, quick shuffles that travel
  s[5].kick_share = 0.4, s[5].kick_height = 0.2;                  // flicks
  // Heel-toe swivels between the steps, shuffles.
  s[5].step_share = 0.8, s[5].swivel_share = 0.9, s[5].quick_share = 0.6;
  // waack: arm whips over the head, points, poses; upright, arms high.
  s[6].genre = "gWA", s[6].stance_width = 0.28, s[6].drop = 0.02, s[6].groove = 0.05;
  s[6].lean_deg = -3, s[6].arm = MakeArm(-60, 10, 30), s[6].arm_bias = Bias(15, -5, 0);
  s[6].energy = 2.19, s[6].sharpness = 2.0;
  s[6].moves = {{"waack", 4}, {"point", 1.5}, {"sway", 1}, {"freeze", 0.5}};
  s[6].basic_moves = {"waack", "point"};
  s[6].arm_flow = 55, s[6].step_share = 0.8, s[6].step_lift = 0.1;  // whips on light feet
  s[6].kick_share = 0.15, s[6].kick_height = 0.25;
  s[6].swivel_share = 0.6, s[6].quick_share = 0.3;
  // krump: stomps, chest pops, jabs; low, wide, forward, arms bent high, hard.
  s[7].genre = "gKR", s[7].stance_width = 0.44, s[7].turnout_deg = 10, s[7].drop = 0.09;
  s[7].groove = 0.1, s[7].lean_deg = 16, s[7].arm = MakeArm(-45, 30, 85);
  s[7].arm_bias = Bias(10, 10, 25), s[7].energy = 2.38, s[7].sharpness = 2.5;
  s[7].moves = {{"stomp", 3}, {"chest_pop", 3}, {"punch", 1}, {"hop", 0.5}};
  s[7].basic_moves = {"stomp", "chest_pop"};
  s[7].step_lift = 0.24, s[7].step_reach = 0.18;  // stomps
  s[7].kick_share = 0.1, s[7].kick_height = 0.22, s[7].level_range = 0.22;
  s[7].swivel_share = 0.4, s[7].quick_share = 0.15;
  // street jazz: jazz squares, rock steps, kicks, turns; upright, turned out, arms out.
  s[8].genre = "gJS", s[8].stance_width = 0.26, s[8].turnout_deg = 15, s[8].drop = 0.025;
  s[8].groove = 0.06, s[8].lean_deg = 2, s[8].arm = MakeArm(-50, 15, 25);
  s[8].arm_bias = Bias(5, -10, -5), s[8].energy = 2.2, s[8].sharpness = 1.2;
  s[8].moves = {{"jazz_square", 3}, {"rock_step", 2}, {"kick", 1.5}, {"turn", 1}, {"sway", 0.5}};
  s[8].basic_moves = {"jazz_square", "rock_step"};
  s[8].step_share = 0.9, s[8].step_lift = 0.12, s[8].arm_flow = 40;
  s[8].kick_share = 0.4, s[8].kick_height = 0.45, s[8].level_range = 0.26;  // jazz kicks
  s[8].swivel_share = 0.8, s[8].quick_share = 0.4;  // swivels, kick-ball-changes
  // ballet jazz, in 3/4: balances, waltz boxes and turns, port de bras; turned out, rising,
  // arms rounded.
  s[9].genre = "gJB", s[9].stance_width = 0.2, s[9].turnout_deg = 30, s[9].drop = 0.01;
  s[9].groove = -0.04, s[9].lean_deg = -4, s[9].arm = MakeArm(-55, 35, 40);
  s[9].arm_bias = Bias(10, 15, 10), s[9].energy = 1.62, s[9].sharpness = 1.0;
  s[9].moves = {{"balance", 3}, {"waltz_box", 2}, {"waltz_turn", 2}, {"port_de_bras", 2}};
  s[9].basic_moves = {"balance", "port_de_bras"};
  s[9].step_lift = 0.1, s[9].arm_flow = 30;  // small steps on the ball of the foot, rounded arms
  s[9].kick_share = 0.35, s[9].kick_height = 0.4;   // battements and developpes
  s[9].level_range = 0.2;                           // plies
  s[9].swivel_share = 0.5, s[9].quick_share = 0.4;  // pas de bourree
  return s;
}

}  // namespace

Pose DanceStyle::Neutral() const {
  Pose p;
  p.drop = drop;
  p.spine_bend = lean_deg;
  p.neck_bend = -0.5 * lean_deg;  // eyes stay on the audience
  p.left = arm;
  p.right = arm;
  return p;
}

const std::vector<DanceStyle>& DanceStyles() {
  static const std::vector<DanceStyle> styles = MakeStyles();
  return styles;
}

Dancer MakeDancer(int id) {
  util::Random random(util::MixSeed(0xda9ce5ull, static_cast<std::uint64_t>(id)));
  Dancer d;
  d.id = id;
  d.amplitude = random.Uniform(0.85, 1.15);
  d.sharpness = random.Uniform(0.85, 1.2);
  d.width = random.Uniform(0.9, 1.12);
  d.arm_raise = random.Uniform(-6.0, 6.0);
  d.smpl_scaling = random.Uniform(88.0, 100.0);  // AIST++'s smpl_scaling lies around 89-99
  return d;
}

}  // namespace choreo::synth
