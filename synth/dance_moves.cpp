#include "synth/dance_moves.h"

#include <algorithm>
#include <cmath>

namespace choreo::synth {
namespace {

constexpr double kDegrees = M_PI / 180.0;
constexpr double kToeForward = 0.075;  // toes sit this far in front of the pelvis at rest

Eigen::Vector2d RotateHeading(const Eigen::Vector2d& v, double heading_deg) {
  const double c = std::cos(heading_deg * kDegrees), s = std::sin(heading_deg * kDegrees);
  return {v.x() * c + v.y() * s, -v.x() * s + v.y() * c};  // Ry(heading) on (x, 0, z)
}

Arm A(double raise, double forward, double elbow, double twist = 0.0, double wrist = 0.0) {
  Arm a;
  a.raise = raise, a.forward = forward, a.elbow = elbow, a.twist = twist, a.wrist_flex = wrist;
  return a;
}

constexpr Side kL = Side::kLeft;
constexpr Side kR = Side::kRight;
using V2 = Eigen::Vector2d;
using V3 = Eigen::Vector3d;

// ---- 4/4 moves (2 or 4 beats) -------------------------------------------------------------

// Weight rocks from foot to foot, arms swing loosely, head tilts.
void Groove(MoveContext& c) {
  Pose p = c.Neutral();
  p.weight = 0.3, p.shift_x = 0.02, p.pelvis_roll = -3, p.spine_side = 4, p.neck_side = -4;
  p.left = A(-68, 35, 60), p.right = A(-76, -5, 30);
  c.Key(1, c.Energized(p));
  c.Key(2, c.Energized(Mirrored(p)));
}

// The down bounce: knees and chest sink on the beat, fists pump.
void Bounce(MoveContext& c) {
  Pose down = c.Neutral();
  down.drop += 0.03, down.spine_bend += 8, down.neck_bend = 8;
  down.left = down.right = A(-55, 45, 100);
  Pose up = c.Neutral();
  up.spine_bend += 2, up.neck_bend = -2;
  up.left = up.right = A(-70, 25, 60);
  c.Key(1, c.Energized(down), 1.0, 1.3);
  c.Key(2, c.Energized(up), 1.0, 1.3);
}

// Step out to the right, close the left foot to it; the arms open and close.
void StepTouch(MoveContext& c) {
  const double d = 0.22 * std::min(c.Energy(), 1.2);
  Pose out = c.Neutral();
  out.weight = 0.85, out.spine_side = -4, out.neck_side = 3;
  out.left = out.right = A(-45, 35, 70);
  Pose in = c.Neutral();
  in.weight = 0.6, in.spine_bend += 4;
  in.left = in.right = A(-40, 70, 95);
  c.Key(1, c.Energized(out));
  c.Key(2, c.Energized(in));
  c.Step(kR, 0.0, 1.0, c.Home(kR) + V2(-d, 0), 0.06);
  c.Step(kL, 1.0, 2.0, c.Home(kL) + V2(-d, 0), 0.05);
}

// A wave through the arms: one arm rises and ripples while the other sinks, then the other.
void ArmWave(MoveContext& c) {
  Pose p = c.Neutral();
  p.weight = 0.7, p.pelvis_roll = 4, p.spine_side = 8, p.neck_side = -5;
  p.right = A(40, 10, 30, 0, -30);
  p.left = A(-10, 10, 60, 0, 30);
  c.Key(1, c.Energized(p), 0.5);
  c.Key(2, c.Energized(Mirrored(p)), 0.5);
}

// A full turn to the left in four steps, the arms wrapped in, opening at the end.
void Turn(MoveContext& c) {
  Pose p = c.Neutral();
  p.left = p.right = A(-45, 70, 100);
  p.spine_twist = 10;
  for (int beat = 1; beat <= 4; ++beat) {
    const double heading = 90.0 * beat;
    const Side stepping = beat % 2 == 1 ? kR : kL;
    const Side planted = beat % 2 == 1 ? kL : kR;
    c.Step(stepping, beat - 1, beat, c.Home(stepping, heading), 0.05, heading);
    c.Pivot(planted, beat - 1, beat, heading);
    Pose k = p;
    k.heading = heading;
    k.weight = stepping == kR ? 0.6 : 0.4;
    if (beat == 4) k.left = k.right = A(-30, 40, 40), k.spine_twist = 0;
    c.Key(beat, c.Energized(k), 1.0, 0.5);
  }
}

// Kick the right leg forward on the beat, arms counter-swinging.
void Kick(MoveContext& c) {
  const double e = std::min(c.Energy(), 1.3);
  Pose kick = c.Neutral();
  kick.weight = 0.05, kick.spine_bend -= 6, kick.pelvis_pitch = -5;
  kick.left = A(-20, 70, 30), kick.right = A(-50, -30, 20);
  c.Key(1, c.Energized(kick), 1.2, 0.3);
  c.Key(2, c.Neutral());
  const V2 home = c.Home(kR);
  c.Kick(kR, 0.35, 1.0, 1.8, V3(home.x() * 0.6, 0.12 + 0.3 * e, 0.4 * e), 30, home);
}

// The right knee comes up on the beat, the opposite arm pumps.
void KneeLift(MoveContext& c) {
  Pose up = c.Neutral();
  up.weight = 0.05, up.spine_bend += 6;
  up.left = A(-50, 50, 95), up.right = A(-65, -20, 60);
  c.Key(1, c.Energized(up), 1.2, 0.5);
  c.Key(2, c.Neutral());
  const V2 home = c.Home(kR);
  c.Kick(kR, 0.3, 1.0, 1.8, V3(home.x(), 0.22 + 0.08 * c.Energy(), 0.15), 25, home);
}

// Punch with the right arm, then the left, the torso twisting into it.
void Punch(MoveContext& c) {
  Pose p = c.Neutral();
  p.weight = 0.4, p.shift_z = 0.02, p.spine_twist = 15, p.pelvis_yaw = 6;  // right shoulder forward
  p.right = A(0, 85, 5), p.left = A(-65, 20, 120);
  c.Key(1, c.Energized(p), 1.5);
  c.Key(2, c.Energized(Mirrored(p)), 1.5);
}

// Locking: point up and out with the right arm, then drop into a lock.
void Point(MoveContext& c) {
  Pose point = c.Neutral();
  point.weight = 0.6, point.neck_twist = -25, point.spine_twist = -8;
  point.right = A(45, 40, 0), point.left = A(-55, -25, 100);
  Pose lock = c.Neutral();
  lock.spine_bend = 25, lock.drop += 0.04, lock.neck_bend = 10;
  lock.left = lock.right = A(-60, 50, 80);
  c.Key(1, c.Energized(point), 1.5);
  c.Key(2, c.Energized(lock), 1.5);
}

// Popping: a chest hit with robot arms, the forearm up, then the other side.
void Pop(MoveContext& c) {
  Pose p = c.Neutral();
  p.spine_bend = -8, p.neck_bend = -5;
  p.right = A(0, 0, 90, -70), p.left = A(-80, 0, 0);
  c.Key(1, c.Energized(p), 1.2, 0.3);
  c.Key(2, c.Energized(Mirrored(p)), 1.2, 0.3);
}

// Waacking: the right arm whips over the head while the left swings out low, then swap.
void Waack(MoveContext& c) {
  Pose p = c.Neutral();
  p.spine_side = -6, p.weight = 0.45;
  p.right = A(75, 20, 70, -40), p.left = A(-40, 60, 20);
  c.Key(1, c.Energized(p), 1.3);
  c.Key(2, c.Energized(Mirrored(p)), 1.3);
}

// House jacking: the torso rolls forward into the beat and back.
void Jack(MoveContext& c) {
  Pose in = c.Neutral();
  in.spine_bend = 22, in.drop += 0.04, in.neck_bend = 12, in.pelvis_pitch = 8;
  in.left = in.right = A(-50, 60, 70);
  Pose out = c.Neutral();
  out.spine_bend = -6, out.neck_bend = -8, out.pelvis_pitch = -6;
  out.left = out.right = A(-72, -15, 40);
  c.Key(1, c.Energized(in), 1.0, 0.5);
  c.Key(2, c.Energized(out), 1.0, 0.5);
}

// Tap the right toe out to the side on the beat and bring it back.
void ToeTap(MoveContext& c) {
  Pose tap = c.Neutral();
  tap.weight = 0.2, tap.spine_side = -5;
  tap.left = A(-60, 40, 70), tap.right = A(-70, -10, 40);
  c.Key(1, c.Energized(tap));
  c.Key(2, c.Neutral());
  c.Step(kR, 0.0, 1.0, c.Home(kR) + V2(-0.2, 0.05), 0.05, -10);
  c.Step(kR, 1.0, 2.0, c.Home(kR), 0.04);
}

// Breaking toprock: the right foot crosses in front, back, then the left.
void Toprock(MoveContext& c) {
  Pose open = c.Neutral();
  open.weight = 0.7, open.pelvis_yaw = 12, open.spine_twist = 10;
  open.left = open.right = A(-15, 10, 40);
  Pose close = c.Neutral();
  close.spine_bend += 6;
  close.left = close.right = A(-50, 60, 90);
  const V2 cross(c.Home(kL).x() - 0.05, 0.2);
  c.Step(kR, 0.0, 1.0, cross, 0.08, 20);
  c.Key(1, c.Energized(open));
  c.Step(kR, 1.0, 2.0, c.Home(kR), 0.06);
  c.Key(2, c.Energized(close));
  c.Step(kL, 2.0, 3.0, V2(-cross.x(), cross.y()), 0.08, -20);
  c.Key(3, c.Energized(Mirrored(open)));
  c.Step(kL, 3.0, 4.0, c.Home(kL), 0.06);
  c.Key(4, c.Energized(Mirrored(close)));
}

// Krump stomp: the right foot comes down hard on the beat, arms and chest slam down.
void Stomp(MoveContext& c) {
  Pose slam = c.Neutral();
  slam.weight = 0.6, slam.spine_bend = 22, slam.neck_bend = 5, slam.drop += 0.05;
  slam.left = slam.right = A(-40, 50, 85);
  Pose rise = c.Neutral();
  rise.spine_bend = -5;
  rise.left = rise.right = A(15, 35, 95);
  c.Step(kR, 0.2, 1.0, c.Home(kR) + V2(0, 0.1), 0.15, 0, 0, 2.5);
  c.Key(1, c.Energized(slam), 1.2);
  c.Step(kR, 1.2, 2.0, c.Home(kR), 0.04);
  c.Key(2, c.Energized(rise));
}

// Krump chest pop: the chest thrusts out, then caves in with the arms swinging down.
void ChestPop(MoveContext& c) {
  Pose out = c.Neutral();
  out.spine_bend = -15, out.neck_bend = -10, out.drop += 0.02;
  out.left = out.right = A(10, 20, 110, -30);
  Pose in = c.Neutral();
  in.spine_bend = 28, in.neck_bend = 10, in.drop += 0.06;
  in.left = in.right = A(-45, 55, 70);
  c.Key(1, c.Energized(out), 1.2);
  c.Key(2, c.Energized(in), 1.2);
}

// Jazz square: cross, back, side, together.
void JazzSquare(MoveContext& c) {
  const V2 hl = c.Home(kL), hr = c.Home(kR);
  c.Step(kR, 0.0, 1.0, V2(hl.x() - 0.04, 0.18), 0.06, 15);
  c.Step(kL, 1.0, 2.0, hl + V2(0, -0.18), 0.06);
  c.Step(kR, 2.0, 3.0, hr + V2(-0.05, -0.05), 0.06);
  c.Step(kL, 3.0, 4.0, hl, 0.06);
  Pose p1 = c.Neutral();
  p1.weight = 0.8, p1.spine_twist = 10, p1.left = p1.right = A(-40, 60, 30, 0, -20);
  Pose p2 = c.Neutral();
  p2.weight = 0.2, p2.spine_bend -= 3, p2.left = p2.right = A(-10, 10, 20, 0, -30);
  Pose p3 = c.Neutral();
  p3.weight = 0.8, p3.spine_side = -6, p3.right = A(50, 20, 20), p3.left = A(-40, 20, 30);
  Pose p4 = c.Neutral();
  p4.weight = 0.4;
  c.Key(1, c.Energized(p1));
  c.Key(2, c.Energized(p2));
  c.Key(3, c.Energized(p3));
  c.Key(4, c.Energized(p4));
}

// Rock step: rock back onto the right foot, then replace the weight forward.
void RockStep(MoveContext& c) {
  Pose back = c.Neutral();
  back.weight = 0.85, back.spine_bend -= 3;
  back.right = A(-60, -30, 60), back.left = A(-45, 50, 60);
  c.Step(kR, 0.0, 1.0, c.Home(kR) + V2(0, -0.25), 0.05);
  c.Key(1, c.Energized(back));
  c.Step(kR, 1.0, 2.0, c.Home(kR), 0.05);
  c.Key(2, c.Neutral());
}

// Sway from side to side with the feet planted, arms flowing.
void Sway(MoveContext& c) {
  Pose p = c.Neutral();
  p.weight = 0.2, p.shift_x = 0.04, p.spine_side = 8, p.neck_side = -4, p.pelvis_roll = -4;
  p.left = A(-20, 40, 40), p.right = A(-70, 20, 30);
  c.Key(1, c.Energized(p), 0.6);
  c.Key(2, c.Energized(Mirrored(p)), 0.6);
}

// A small hop in place, landing on the beat.
void HopMove(MoveContext& c) {
  Pose land = c.Neutral();
  land.drop += 0.06, land.spine_bend += 6;
  land.left = land.right = A(30, 40, 60);
  c.Hop(0.2, 0.6, 1.0, 0.06 + 0.04 * std::min(c.Energy(), 1.3));
  c.Key(1, c.Energized(land), 1.0, 0.0);
  c.Key(2, c.Neutral());
}

// Hit a pose on the beat and hold it through the next.
void Freeze(MoveContext& c) {
  Pose p = c.Neutral();
  p.weight = 0.55, p.spine_twist = 10, p.neck_twist = -20, p.spine_bend -= 4;
  p.right = A(60, 30, 10), p.left = A(-30, 80, 110);
  c.Key(1, c.Energized(p), 1.5, 0.0);
  c.Key(2, c.Energized(p), 1.0, 0.0);
}

// ---- 3/4 moves (3 or 6 beats) -------------------------------------------------------------

// Balance (balancé): step to the side in plié, close behind on the ball of the foot, step.
void Balance(MoveContext& c) {
  const V2 hl = c.Home(kL), hr = c.Home(kR);
  c.Step(kR, 0.0, 1.0, hr + V2(-0.2, 0), 0.05);
  c.Step(kL, 1.0, 2.0, hl + V2(-0.17, -0.06), 0.04, 0, 20);
  c.Pivot(kR, 1.0, 2.0, 0, 15);
  c.Step(kR, 2.0, 3.0, hr + V2(-0.2, 0), 0.03);
  c.Pivot(kL, 2.0, 3.0, 0, 0);
  Pose p1 = c.Neutral();
  p1.weight = 0.9, p1.drop += 0.04, p1.spine_side = -6, p1.neck_twist = -15;
  p1.right = A(-20, 20, 30), p1.left = A(-35, 65, 50);
  Pose p2 = p1;
  p2.weight = 0.3, p2.drop -= 0.06;
  Pose p3 = p1;
  p3.weight = 0.8, p3.drop -= 0.03;
  c.Key(1, c.Energized(p1));
  c.Key(2, c.Energized(p2));
  c.Key(3, c.Energized(p3));
}

// Waltz box: forward, side, close; back, side, close. Rise and fall on every bar.
void WaltzBox(MoveContext& c) {
  const V2 hl = c.Home(kL), hr = c.Home(kR);
  c.Step(kR, 0.0, 1.0, hr + V2(0, 0.25), 0.04);
  c.Step(kL, 1.0, 2.0, hl + V2(0.2, 0.25), 0.04);
  c.Step(kR, 2.0, 3.0, hr + V2(0.2, 0.25), 0.03);
  c.Step(kL, 3.0, 4.0, hl + V2(0.2, 0), 0.04);
  c.Step(kR, 4.0, 5.0, hr, 0.04);
  c.Step(kL, 5.0, 6.0, hl, 0.03);
  static constexpr double kDrop[6] = {0.03, -0.02, -0.01, 0.03, -0.02, -0.01};
  static constexpr double kWeight[6] = {0.8, 0.2, 0.6, 0.2, 0.8, 0.4};
  for (int beat = 1; beat <= 6; ++beat) {
    Pose p = c.Neutral();
    p.drop += kDrop[beat - 1], p.weight = kWeight[beat - 1];
    p.spine_side = beat <= 3 ? 5 : -5;
    p.left = A(-5, 40, 60), p.right = A(-30, 60, 80);
    c.Key(beat, c.Energized(p));
  }
}

// Waltz turn: half a turn in three steps, arms rising to fifth position.
void WaltzTurn(MoveContext& c) {
  for (int beat = 1; beat <= 3; ++beat) {
    const double heading = 60.0 * beat;
    const Side stepping = beat == 2 ? kL : kR;
    const Side planted = beat == 2 ? kR : kL;
    c.Step(stepping, beat - 1, beat, c.Home(stepping, heading), 0.04, heading);
    c.Pivot(planted, beat - 1, beat, heading, beat == 2 ? 10 : 0);
    Pose p = c.Neutral();
    p.heading = heading;
    p.weight = stepping == kR ? 0.7 : 0.3;
    p.drop += beat == 1 ? 0.03 : -0.02;
    p.left = p.right = beat == 3 ? A(70, 20, 40) : A(-20, 50, 40);
    c.Key(beat, c.Energized(p), 1.0, 0.5);
  }
}

// Port de bras: the arms travel through first, second and fifth positions.
void PortDeBras(MoveContext& c) {
  Pose first = c.Neutral();
  first.drop += 0.03, first.spine_side = 4, first.neck_twist = 15;
  first.left = first.right = A(-45, 70, 50);
  Pose second = c.Neutral();
  second.spine_side = -4, second.neck_twist = -15;
  second.left = second.right = A(-5, 10, 20);
  Pose fifth = c.Neutral();
  fifth.drop -= 0.02, fifth.neck_bend = -10;
  fifth.left = fifth.right = A(70, 20, 45);
  c.Key(1, c.Energized(first), 0.8);
  c.Key(2, c.Energized(second), 0.8);
  c.Key(3, c.Energized(fifth), 0.8);
}

}  // namespace

MoveContext::MoveContext(DanceTracks& tracks, const MoveFrame& frame, const DanceStyle& style,
                         const Dancer& dancer, int beats, util::Random& random)
    : tracks_(tracks),
      frame_(frame),
      style_(style),
      dancer_(dancer),
      beats_(beats),
      random_(random) {
  energy_ = style.energy * dancer.amplitude * random.Uniform(0.9, 1.1);
  // Dancers change level from phrase to phrase: down into a low stance for a few beats (a
  // squat, a plie, a get-down), then back up to their standing level.
  const double level = random.Uniform();
  level_ = style.level_range * dancer.amplitude * level;
}

double MoveContext::StanceWidth() const {
  return style_.stance_width * dancer_.width;
}

Pose MoveContext::Neutral() const {
  Pose p = style_.Neutral();
  p.left.raise += dancer_.arm_raise;
  p.right.raise += dancer_.arm_raise;
  return p;
}

Pose MoveContext::Energized(const Pose& target) const {
  const PoseChannels n = ToChannels(Neutral());
  PoseChannels t = ToChannels(target);
  for (int i = 2; i < kPoseChannels; ++i)
    t[i] = n[i] + energy_ * (t[i] - n[i]);  // not heading, weight
  return FromChannels(t);
}

double MoveContext::Sharp(double factor) const {
  // Real dancers' hands move all the time (AIST++: median hand speed 0.7 of the mean), so a hit
  // only tightens the ease a little; holding each key longer made the hands stop and snap.
  constexpr double kHitScale = 0.05;
  return 1.0 +
         kHitScale * (std::clamp(style_.sharpness * dancer_.sharpness * factor, 1.0, 2.5) - 1.0);
}

Side MoveContext::Actual(Side side) const {
  if (!frame_.mirrored) return side;
  return side == Side::kLeft ? Side::kRight : Side::kLeft;
}

Eigen::Vector3d MoveContext::World(const Eigen::Vector2d& local, double height) const {
  const Eigen::Vector2d mirrored(frame_.mirrored ? -local.x() : local.x(), local.y());
  const Eigen::Vector2d w = frame_.center + RotateHeading(mirrored, frame_.heading_deg);
  return {w.x(), height, w.y()};
}

double MoveContext::FootYaw(Side actual, double local_yaw_deg) const {
  const double turnout = actual == Side::kLeft ? style_.turnout_deg : -style_.turnout_deg;
  const double yaw =
      frame_.heading_deg + (frame_.mirrored ? -local_yaw_deg : local_yaw_deg) + turnout;
  return yaw * kDegrees;
}

void MoveContext::HoldFoot(Side actual, double beat) {
  FootTrack& track = tracks_.feet[static_cast<int>(actual)];
  FootKey hold = track.Last();
  if (hold.beat >= beat) return;
  hold.beat = beat, hold.lift = 0.0, hold.sharpness = 1.0, hold.contact = FootContact::kBall;
  track.Add(hold);
}

Eigen::Vector2d MoveContext::Home(Side side, double heading_deg) const {
  const double half = 0.5 * StanceWidth() + 0.04;
  const Eigen::Vector2d home(side == Side::kLeft ? half : -half, kToeForward);
  return RotateHeading(home, heading_deg);
}

void MoveContext::Key(int beat, const Pose& pose, double sharpness, double groove) {
  Pose styled = pose;
  for (Arm* arm : {&styled.left, &styled.right}) {
    arm->raise += style_.arm_bias.raise;
    arm->forward += style_.arm_bias.forward;
    arm->elbow += style_.arm_bias.elbow;
    // Real arms never return to quite the same place: each key wanders a little, so the hands
    // keep travelling from beat to beat even when a move repeats a pose.
    arm->raise += style_.arm_flow * random_.Uniform(-1.0, 1.0);
    arm->forward += style_.arm_flow * random_.Uniform(-1.0, 1.0);
    arm->elbow += 1.5 * style_.arm_flow * random_.Uniform(-1.0, 1.0);
  }
  if (style_.torso_flow > 0.0) {  // (no draws at 0, so styles without it keep their dances)
    // Nor does the torso: the chest and head keep bending, twisting and tilting between keys.
    styled.spine_bend += style_.torso_flow * random_.Uniform(-1.0, 1.0);
    styled.spine_twist += style_.torso_flow * random_.Uniform(-1.0, 1.0);
    styled.spine_side += style_.torso_flow * random_.Uniform(-1.0, 1.0);
    styled.neck_bend += 1.5 * style_.torso_flow * random_.Uniform(-1.0, 1.0);
    styled.neck_twist += 1.5 * style_.torso_flow * random_.Uniform(-1.0, 1.0);
  }
  styled.drop += level_;
  Pose p = Clamped(frame_.mirrored ? Mirrored(styled) : styled);
  p.heading += frame_.heading_deg;
  const PoseChannels channels = ToChannels(p);
  const double b = Beat(beat);
  const double sharp = Sharp(sharpness);
  for (int i = 0; i < kPoseChannels; ++i) tracks_.pose[i].Add(b, channels[i], sharp);
  tracks_.groove.Add(b - 0.5, 0.0);
  tracks_.groove.Add(b,
                     style_.groove * dancer_.amplitude * groove);  // smooth: a hit would add stops
}

void MoveContext::Step(Side side, double from, double to, const Eigen::Vector2d& toe, double lift,
                       double yaw_deg, double pitch_deg, double sharpness) {
  const Side actual = Actual(side);
  HoldFoot(actual, Beat(from));
  FootKey key;
  key.beat = Beat(to);
  key.toe = World(toe, 0.0);
  key.yaw = FootYaw(actual, yaw_deg);
  key.pitch = pitch_deg * kDegrees;
  // Moves give the lift of a relaxed dancer; energetic styles and dancers lift their feet higher.
  key.lift = lift * std::clamp(energy_, 1.0, 2.0);
  key.sharpness = Sharp(sharpness);
  tracks_.feet[static_cast<int>(actual)].Add(key);
}

void MoveContext::InsertStep(Side side, double from, double to, const Eigen::Vector2d& toe,
                             double lift) {
  const Side actual = Actual(side);
  FootKey key;
  key.beat = Beat(to);
  key.toe = World(toe, 0.0);
  key.yaw = FootYaw(actual, 0.0);
  key.lift = lift;
  key.sharpness = Sharp(1.0);
  tracks_.feet[static_cast<int>(actual)].InsertSwing(Beat(from), {key});
}

void MoveContext::InsertTurn(Side side, double from, double to, double yaw_deg,
                             FootContact contact) {
  const Side actual = Actual(side);
  tracks_.feet[static_cast<int>(actual)].InsertTurn(Beat(from), Beat(to), FootYaw(actual, yaw_deg),
                                                    contact);
}

double MoveContext::TurnedOut(Side side) const {
  const Side actual = Actual(side);
  const double yaw = tracks_.feet[static_cast<int>(actual)].At(Beat(0.0)).yaw;
  const double turned = std::remainder(yaw - FootYaw(actual, 0.0), 2.0 * M_PI) / kDegrees;
  return frame_.mirrored ? -turned : turned;
}

std::vector<FootKey> MoveContext::KickKeys(Side actual, double at, double to,
                                           const Eigen::Vector3d& peak, double pitch_deg,
                                           const Eigen::Vector2d& land) const {
  FootKey up;
  up.beat = Beat(at);
  up.toe = World(Eigen::Vector2d(peak.x(), peak.z()), peak.y());
  up.yaw = FootYaw(actual, 0.0);
  up.pitch = pitch_deg * kDegrees;
  up.sharpness = Sharp(1.0);
  FootKey down = up;
  down.beat = Beat(to);
  down.toe = World(land, 0.0);
  down.pitch = 0.0;
  down.lift = 0.02;
  down.sharpness = 1.0;
  return {up, down};
}

void MoveContext::Kick(Side side, double from, double at, double to, const Eigen::Vector3d& peak,
                       double pitch_deg, const Eigen::Vector2d& land) {
  const Side actual = Actual(side);
  HoldFoot(actual, Beat(from));
  for (const FootKey& key : KickKeys(actual, at, to, peak, pitch_deg, land))
    tracks_.feet[static_cast<int>(actual)].Add(key);
}

void MoveContext::InsertKick(Side side, double from, double at, double to,
                             const Eigen::Vector3d& peak, double pitch_deg,
                             const Eigen::Vector2d& land) {
  const Side actual = Actual(side);
  tracks_.feet[static_cast<int>(actual)].InsertSwing(
      Beat(from), KickKeys(actual, at, to, peak, pitch_deg, land));
}

void MoveContext::Pivot(Side side, double from, double to, double yaw_deg, double pitch_deg) {
  const Side actual = Actual(side);
  HoldFoot(actual, Beat(from));
  FootKey key = tracks_.feet[static_cast<int>(actual)].Last();
  key.beat = Beat(to);
  key.yaw = FootYaw(actual, yaw_deg);
  key.pitch = pitch_deg * kDegrees;
  key.lift = 0.0;
  key.sharpness = 1.0;
  key.contact = FootContact::kBall;
  tracks_.feet[static_cast<int>(actual)].Add(key);
}

void MoveContext::Hop(double from, double peak, double to, double height) {
  tracks_.hop.Add(Beat(from), 0.0);
  tracks_.hop.Add(Beat(peak), height);
  tracks_.hop.Add(Beat(to), 0.0);
}

const std::vector<MoveSpec>& Moves() {
  static const std::vector<MoveSpec> moves = {
      {"groove", 2, 0.0, true, Groove},
      {"bounce", 2, 0.0, false, Bounce},
      {"step_touch", 2, -0.22, false, StepTouch},
      {"arm_wave", 2, 0.0, true, ArmWave},
      {"turn", 4, 0.0, false, Turn},
      {"kick", 2, 0.0, false, Kick},
      {"knee_lift", 2, 0.0, false, KneeLift},
      {"punch", 2, 0.0, true, Punch},
      {"point", 2, 0.0, false, Point},
      {"pop", 2, 0.0, true, Pop},
      {"waack", 2, 0.0, true, Waack},
      {"jack", 2, 0.0, false, Jack},
      {"toe_tap", 2, 0.0, false, ToeTap},
      {"toprock", 4, 0.0, true, Toprock},
      {"stomp", 2, 0.0, false, Stomp},
      {"chest_pop", 2, 0.0, false, ChestPop},
      {"jazz_square", 4, 0.0, false, JazzSquare},
      {"rock_step", 2, 0.0, false, RockStep},
      {"sway", 2, 0.0, true, Sway},
      {"hop", 2, 0.0, false, HopMove},
      {"freeze", 2, 0.0, false, Freeze},
      {"balance", 3, -0.18, false, Balance},
      {"waltz_box", 6, 0.0, false, WaltzBox},
      {"waltz_turn", 3, 0.0, false, WaltzTurn},
      {"port_de_bras", 3, 0.0, false, PortDeBras},
  };
  return moves;
}

const MoveSpec* FindMove(std::string_view name) {
  for (const MoveSpec& m : Moves()) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

}  // namespace choreo::synth
