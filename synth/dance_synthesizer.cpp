#include "synth/dance_synthesizer.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/motion/forward_kinematics.h"
#include "core/util/random.h"
#include "synth/dance_moves.h"
#include "synth/joint_limits.h"

namespace choreo::synth {
namespace {

constexpr double kDegrees = M_PI / 180.0;
constexpr double kStandHeight = 0.95;  // root above the floor with straight legs and flat feet
constexpr double kToeForward = 0.075;
// The pelvis moves back this much per metre it sinks, so the shins stay steep in a deep bounce.
constexpr double kSitBack = 0.9;
// Deepest knee bend of a bounce: deeper, the ankle would have to bend beyond its limit.
constexpr double kDeepestKneeDeg = 70.0;
constexpr double kLiftedKneeHeight = 0.2;  // metres
constexpr double kReachSlack = 3.0;        // metres of pelvis rise allowed per metre of foot lift
// A sink deeper than kSquatFrom (metres) raises the heels, fully kSquatHeelRaise at
// kSquatFrom + kSquatRange, and lets the knees bend kSquatExtraKneeDeg further.
constexpr double kSquatFrom = 0.12, kSquatRange = 0.12;
constexpr double kSquatHeelRaise = 18.0 * kDegrees;
constexpr double kWidestKneeTurn = 25.0 * kDegrees;  // from where the pelvis faces
constexpr int kContactIterations = 4;  // of the leg's IK, to keep a planted foot's contact point
constexpr double kSquatExtraKneeDeg = 20.0;
// The legs keep a degree inside the hip's flexion and twist limits (synth/joint_limits.h).
constexpr double kHipFlexionMaxDeg = HumanJointLimits{}.hip_flexion_deg - 1.0;
constexpr double kHipTwistMaxDeg = HumanJointLimits{}.hip_twist_deg - 1.0;

Eigen::Vector2d RotateHeading(const Eigen::Vector2d& v, double heading_rad) {
  const double c = std::cos(heading_rad), s = std::sin(heading_rad);
  return {v.x() * c + v.y() * s, -v.x() * s + v.y() * c};
}

// The moves of `style` that fit the meter.
std::vector<const MoveSpec*> Vocabulary(const DanceStyle& style, int beats_per_bar,
                                        std::vector<double>* weights) {
  std::vector<const MoveSpec*> moves;
  for (const auto& [name, weight] : style.moves) {
    const MoveSpec* move = FindMove(name);
    Require(move != nullptr, ErrorKind::kInternal,
            "dance style uses unknown move " + std::string(name));
    const bool fits = beats_per_bar == 3 ? move->beats % 3 == 0 : move->beats % 2 == 0;
    if (!fits) continue;
    moves.push_back(move);
    weights->push_back(weight);
  }
  Require(!moves.empty(), ErrorKind::kInternal, "dance style has no move for its meter");
  return moves;
}

// Centre of the dancer's frame from where the feet are: halfway between the toes, minus how
// far the toes sit in front of the pelvis.
Eigen::Vector2d CenterOf(const DanceTracks& tracks, double heading_deg) {
  const Eigen::Vector3d l = tracks.feet[0].Last().toe, r = tracks.feet[1].Last().toe;
  const Eigen::Vector2d mid(0.5 * (l.x() + r.x()), 0.5 * (l.z() + r.z()));
  return mid - RotateHeading(Eigen::Vector2d(0, kToeForward), heading_deg * kDegrees);
}

struct Choreography {
  DanceTracks tracks;
  std::vector<PlacedMove> moves;
};

constexpr double kFloorRadius = 1.0;  // the dancer wanders within this far of the middle
// Farthest a footwork step lands from home: farther, the ankle could not keep the foot flat.
constexpr double kLongestStep = 0.25;
constexpr double kWidestStance = 0.5;  // metres between the toes after a footwork step
// Beats both feet stay down after a footwork beat before the next step leaves: the accent.
constexpr double kStepDelay = 0.1;
// Where a ball change's first step lands, in beats after the footwork beat: off the half beat,
// so that its stop does not read as a beat of its own.
constexpr double kQuickLanding = 0.6;

// Where the dancer is heading on the floor; a new spot when the old one is reached, always
// inside the floor, so travel drifts back towards the middle.
struct FloorPath {
  Eigen::Vector2d destination = Eigen::Vector2d::Zero();
  Side next_side = Side::kLeft;

  Eigen::Vector2d Toward(const Eigen::Vector2d& from, double stride, util::Random& random) {
    if ((destination - from).norm() < 0.5 * stride) {
      const double r = kFloorRadius * std::sqrt(random.Uniform());
      const double a = random.Uniform(0.0, 2.0 * M_PI);
      destination = Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
    }
    const Eigen::Vector2d d = destination - from;
    return d.norm() <= stride ? d : Eigen::Vector2d(d * (stride / d.norm()));
  }
};

bool Airborne(const Track& hop, double from, double to) {
  for (double u : {0.25, 0.5, 0.75})
    if (hop.At(from + u * (to - from)) > 0.0) return true;
  return false;
}

// True if the dancer sinks into a squat (heels raised) between `from` and `to`.
bool Squatting(const DanceTracks& tracks, double from, double to) {
  for (double u = 0.0; u <= 1.0; u += 0.125) {
    const double beat = from + u * (to - from);
    if (tracks.pose[2].At(beat) + tracks.groove.At(beat) > kSquatFrom) return true;
  }
  return false;
}

// The free foot swivels on its heel (on its ball in a squat, whose heels are up): back to
// where it faces when it is turned, else out (or, less often, in) by up to the style's swivel.
void Swivel(MoveContext& step, const DanceStyle& style, Side side, bool squatting,
            util::Random& random) {
  const double outward = side == Side::kLeft ? 1.0 : -1.0;
  double yaw = 0.0;
  if (std::abs(step.TurnedOut(side)) < 10.0)
    yaw = outward * (random.Chance(0.7) ? 1.0 : -0.6) * style.swivel_deg * random.Uniform(0.6, 1.0);
  step.InsertTurn(side, kStepDelay, 1.0, yaw, squatting ? FootContact::kBall : FootContact::kHeel);
}

// Footwork between a move's own steps: AIST++ dancers step or shift their weight on most
// beats, so on a beat where both feet stand still the unweighted foot steps (leaving the floor
// after the last beat and landing on this one), part way along the dancer's path, and the
// weight follows it onto the new foot; or it swivels on its heel; or, in a quick ball change,
// the other foot steps after it.
void AddFootwork(DanceTracks& tracks, const DanceStyle& style, const Dancer& dancer, int start,
                 int beats, FloorPath& path, util::Random& random) {
  for (int k = 1; k <= beats; ++k) {
    const double from = start + k - 1, to = start + k;
    if (!tracks.feet[0].StillBetween(from, to) || !tracks.feet[1].StillBetween(from, to) ||
        Airborne(tracks.hop, from, to))
      continue;
    const double weight = tracks.pose[1].At(from);
    const Side side = weight < 0.4 ? Side::kRight : weight > 0.6 ? Side::kLeft : path.next_side;
    const Side other = side == Side::kLeft ? Side::kRight : Side::kLeft;
    MoveFrame frame;
    frame.start_beat = from;
    frame.heading_deg = tracks.pose[0].At(to);
    const Eigen::Vector3d l = tracks.feet[0].At(from).toe, r = tracks.feet[1].At(from).toe;
    frame.center = Eigen::Vector2d(0.5 * (l.x() + r.x()), 0.5 * (l.z() + r.z())) -
                   RotateHeading(Eigen::Vector2d(0, kToeForward), frame.heading_deg * kDegrees);
    MoveContext step(tracks, frame, style, dancer, 1, random);
    if (!random.Chance(style.step_share)) {
      if (random.Chance(style.swivel_share))
        Swivel(step, style, side, Squatting(tracks, from, to), random);
      continue;
    }
    const Eigen::Vector2d travel =
        path.Toward(frame.center, style.stride * dancer.amplitude, random);
    const Eigen::Vector2d local = RotateHeading(travel, -frame.heading_deg * kDegrees);
    // Out to the side, forward or back of home by up to the style's reach (never across the
    // other foot), so that the next step has somewhere to go.
    const double outward = side == Side::kLeft ? 1.0 : -1.0;
    const Eigen::Vector2d reach(outward * random.Uniform(0.0, 1.0), random.Uniform(-1.0, 1.0));
    Eigen::Vector2d offset = local + style.step_reach * reach;
    if (offset.norm() > kLongestStep) offset *= kLongestStep / offset.norm();
    Eigen::Vector2d land = step.Home(side) + offset;
    // No wider than the legs can straddle with both feet flat.
    const auto local_toe = [&](Side s) {
      const Eigen::Vector3d toe = tracks.feet[static_cast<int>(s)].At(from).toe;
      return RotateHeading(Eigen::Vector2d(toe.x(), toe.z()) - frame.center,
                           -frame.heading_deg * kDegrees);
    };
    const Eigen::Vector2d other_local = local_toe(other);
    const Eigen::Vector2d apart = land - other_local;
    if (apart.norm() > kWidestStance) land = other_local + apart * (kWidestStance / apart.norm());
    Side weighted = side;
    if (random.Chance(style.kick_share)) {
      // On the way the free foot flicks up and out in front, toes pointed, then lands.
      const double height = style.kick_height * dancer.amplitude * random.Uniform(0.6, 1.0);
      const Eigen::Vector2d home = step.Home(side);
      const Eigen::Vector3d peak(home.x() + outward * random.Uniform(0.0, 0.5) * height, height,
                                 home.y() + random.Uniform(0.5, 1.0) * height);
      step.InsertKick(side, kStepDelay, 0.55, 1.0, peak, 35.0, land);
    } else if (random.Chance(style.quick_share)) {
      // Ball change: the free foot lands by the middle of the beat, and the other one follows it
      // half as far, landing on the beat.
      const double lift = style.step_lift * random.Uniform(0.5, 0.9);
      step.InsertStep(side, kStepDelay, kQuickLanding, land, lift);
      Eigen::Vector2d follow = other_local + 0.5 * (land - local_toe(side));
      const Eigen::Vector2d spread = follow - land;
      if (spread.norm() > kWidestStance) follow = land + spread * (kWidestStance / spread.norm());
      step.InsertStep(other, kQuickLanding + kStepDelay, 1.0, follow, 0.7 * lift);
      weighted = other;
    } else {
      step.InsertStep(side, kStepDelay, 1.0, land, style.step_lift * random.Uniform(0.7, 1.3));
    }
    const double landed = weighted == Side::kLeft ? 0.2 : 0.8;
    const double move_weight = tracks.pose[1].At(to);
    if (std::abs(move_weight - 0.5) < 0.2) tracks.pose[1].SetValue(to, landed);
    path.next_side = weighted == Side::kLeft ? Side::kRight : Side::kLeft;
  }
}

Choreography Choreograph(const DanceSpec& spec, const Dancer& dancer, int beats_needed,
                         util::Random& random) {
  const DanceStyle& style = DanceStyles()[spec.style];
  Choreography c;
  // Start: the resting pose on the first beat, feet at home, facing about forward.
  MoveFrame frame;
  frame.center = Eigen::Vector2d(random.Uniform(-0.15, 0.15), random.Uniform(-0.15, 0.15));
  frame.heading_deg = random.Uniform(-15.0, 15.0);
  {
    MoveContext start(c.tracks, frame, style, dancer, 0, random);
    start.Key(0, start.Neutral());
    for (Side side : {Side::kLeft, Side::kRight}) {
      FootKey key;
      const Eigen::Vector2d home = start.Home(side);
      const Eigen::Vector2d w = frame.center + RotateHeading(home, frame.heading_deg * kDegrees);
      key.toe = Eigen::Vector3d(w.x(), 0.0, w.y());
      const double turnout = side == Side::kLeft ? style.turnout_deg : -style.turnout_deg;
      key.yaw = (frame.heading_deg + turnout) * kDegrees;
      c.tracks.feet[static_cast<int>(side)].SetHeelToBall(HeelToBall(side));
      c.tracks.feet[static_cast<int>(side)].Add(key);
    }
    c.tracks.hop.Add(0.0, 0.0);
  }

  std::vector<double> weights;
  const std::vector<const MoveSpec*> vocabulary = Vocabulary(style, spec.beats_per_bar, &weights);
  // A basic dance repeats one of the style's basic moves (AIST++ sBM); a free one mixes.
  const MoveSpec* basic = nullptr;
  if (spec.basic) {
    std::vector<const MoveSpec*> basics;
    for (std::string_view name : style.basic_moves) {
      const MoveSpec* m = FindMove(name);
      if (m != nullptr && std::find(vocabulary.begin(), vocabulary.end(), m) != vocabulary.end())
        basics.push_back(m);
    }
    if (!basics.empty()) basic = basics[random.Below(basics.size())];
  }

  FloorPath path;
  path.destination = frame.center;
  const MoveSpec* previous = nullptr;
  std::vector<const MoveSpec*> used;  // a free dance favours moves it has not danced yet
  int repeats = 0;
  bool last_mirrored = random.Chance(0.5);
  int beat = 0;
  while (beat < beats_needed) {
    const MoveSpec* move = basic;
    if (move == nullptr) {
      std::vector<double> w = weights;
      for (std::size_t i = 0; i < vocabulary.size(); ++i) {
        if (vocabulary[i]->beats == 4 && beat % 4 != 0) w[i] = 0.0;  // whole bars only
        if (vocabulary[i] == previous && repeats >= 2) w[i] = 0.0;
        if (std::find(used.begin(), used.end(), vocabulary[i]) == used.end()) w[i] *= 2.0;
      }
      if (std::all_of(w.begin(), w.end(), [](double x) { return x <= 0.0; })) w = weights;
      move = vocabulary[random.Weighted(w)];
    }
    repeats = move == previous ? repeats + 1 : 1;
    if (std::find(used.begin(), used.end(), move) == used.end()) used.push_back(move);
    // Mirror: travelling moves go back towards the middle; one-sided moves alternate sides when
    // repeated, moves that already do both sides keep their order.
    bool mirrored = random.Chance(0.5);
    if (move == previous) mirrored = move->alternates ? last_mirrored : !last_mirrored;
    if (move->travel_x != 0.0) {
      auto distance_after = [&](bool m) {
        const Eigen::Vector2d travel = RotateHeading(
            Eigen::Vector2d(m ? -move->travel_x : move->travel_x, 0), frame.heading_deg * kDegrees);
        return (frame.center + travel).norm();
      };
      if (frame.center.norm() > 0.25) mirrored = distance_after(true) < distance_after(false);
    }
    frame.start_beat = beat;
    frame.mirrored = mirrored;
    MoveContext context(c.tracks, frame, style, dancer, move->beats, random);
    move->build(context);
    AddFootwork(c.tracks, style, dancer, beat, move->beats, path, random);
    // Every beat of the move keyed its pose; the last key's heading is where the dancer faces.
    frame.heading_deg = c.tracks.pose[0].At(beat + move->beats);
    frame.center = CenterOf(c.tracks, frame.heading_deg);
    c.moves.push_back({move->name, beat, move->beats, mirrored});
    previous = move;
    last_mirrored = mirrored;
    beat += move->beats;
  }
  return c;
}

// One frame's targets: the pose keyed at its beat, where the feet are and the ankles should be.
struct FrameTargets {
  Pose pose;
  double drop = 0.0;  // how far the pelvis sinks, groove included
  double hop = 0.0;
  FootState feet[2];
  Eigen::Quaterniond pelvis;
  double deepest_knee_deg = kDeepestKneeDeg;  // the knee bend limit, deeper in a squat
  Eigen::Quaterniond foot_rotation[2];
  Eigen::Vector3d ankle[2];
};

// The tracks at `beat` (time `t`), with slow breathing and head sway on top.
FrameTargets TargetsAt(const DanceTracks& tracks, double beat, double t, double breath_phase,
                       double sway_phase, double floor) {
  FrameTargets targets;
  PoseChannels channels;
  for (int i = 0; i < kPoseChannels; ++i) channels[i] = tracks.pose[i].At(beat);
  Pose pose = FromChannels(channels);
  pose.spine_bend += 0.8 * std::sin(2.0 * M_PI * 0.27 * t + breath_phase);
  pose.neck_twist += 1.5 * std::sin(2.0 * M_PI * 0.19 * t + sway_phase);
  const double heading = pose.heading;
  targets.pose = Clamped(pose);
  targets.pose.heading = heading;
  targets.drop = targets.pose.drop + tracks.groove.At(beat);
  targets.hop = std::max(0.0, tracks.hop.At(beat));
  targets.feet[0] = tracks.feet[0].At(beat);
  targets.feet[1] = tracks.feet[1].At(beat);
  const FootState* feet = targets.feet;

  targets.pelvis = PelvisRotation(targets.pose);
  // In a deep squat the heels come up (about the balls of the feet, which stay where they
  // are), so the knees can bend further than a flat foot's ankle would let them; a lifted
  // foot points its toes as much.
  // (Not while kicking: the squat and the kick together would fold the hip too far.)
  const double kicking =
      std::clamp(std::max(feet[0].Height(), feet[1].Height()) / kLiftedKneeHeight, 0.0, 1.0);
  const double squat =
      (1.0 - kicking) * std::clamp((targets.drop - kSquatFrom) / kSquatRange, 0.0, 1.0);
  targets.deepest_knee_deg = kDeepestKneeDeg + squat * kSquatExtraKneeDeg;
  for (int s = 0; s < 2; ++s) {
    // (A foot swivelling on its heel keeps it down.)
    const bool on_ball = feet[s].contact == FootContact::kBall;
    const double pitch = feet[s].pitch + (on_ball ? squat * kSquatHeelRaise : 0.0);
    targets.foot_rotation[s] = Eigen::AngleAxisd(feet[s].yaw, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX());
    Eigen::Vector3d toe = feet[s].toe;
    toe.y() += floor;
    targets.ankle[s] = toe - ToeFromAnkle(static_cast<Side>(s), targets.foot_rotation[s]);
  }
  return targets;
}

// Pelvis over the feet, towards the one carrying the weight.
Eigen::Vector3d PlacePelvis(const FrameTargets& targets, double floor) {
  const FootState* feet = targets.feet;
  // A foot high in the air (a kick, a knee lift) pulls the pelvis less: the other leg is
  // holding it up.
  Eigen::Vector3d support[2] = {feet[0].toe, feet[1].toe};
  for (int s = 0; s < 2; ++s) {
    const double lifted = std::clamp(feet[s].Height() / kLiftedKneeHeight, 0.0, 1.0);
    support[s] += 0.5 * lifted * (feet[1 - s].toe - feet[s].toe);
  }
  const double blend = 0.2 + 0.6 * targets.pose.weight;
  const Eigen::Vector3d toes = support[0] + blend * (support[1] - support[0]);
  const Eigen::Vector2d offset =
      RotateHeading(Eigen::Vector2d(targets.pose.shift_x,
                                    targets.pose.shift_z - kToeForward - kSitBack * targets.drop),
                    targets.pose.heading * kDegrees);
  return Eigen::Vector3d(toes.x() + offset.x(), floor + kStandHeight - targets.drop,
                         toes.z() + offset.y());
}

// No lower than the knees bend (a deeper bounce would push a foot through the floor and lift
// the other), then no higher than the legs reach to the feet on (or near) the floor: a foot
// that cannot be reached would slide.
void LimitRootHeight(const FrameTargets& targets, const LegIkSettings& ik, Eigen::Vector3d* root) {
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    const Eigen::Vector3d hip = HipPosition(side, *root, targets.pelvis);
    const double dh = std::hypot(hip.x() - targets.ankle[s].x(), hip.z() - targets.ankle[s].z());
    // A lifted foot bends its knee freely (a knee lift, a kick's chamber): the limit eases
    // off over the first kLiftedKneeHeight of the lift, so the pelvis does not rise with it.
    const double lifted = std::clamp(targets.feet[s].Height() / kLiftedKneeHeight, 0.0, 1.0);
    const double knee =
        targets.deepest_knee_deg + lifted * (ik.max_knee_deg - targets.deepest_knee_deg);
    const double folded = 1.001 * LegLength(side, knee);
    if (dh < folded) {
      const double min_hip_y = targets.ankle[s].y() + std::sqrt(folded * folded - dh * dh);
      root->y() = std::max(root->y(), min_hip_y - (hip.y() - root->y()));
    }
  }
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    const double reach = 0.999 * LegLength(side, ik.min_knee_deg);
    const Eigen::Vector3d hip = HipPosition(side, *root, targets.pelvis);
    const double dh = std::hypot(hip.x() - targets.ankle[s].x(), hip.z() - targets.ankle[s].z());
    if (dh < reach) {
      // A foot in the air need not be reached exactly: the bound eases off as it rises
      // (continuously, so the pelvis does not jump when a foot leaves or lands).
      const double slack = kReachSlack * std::max(0.0, targets.feet[s].Height() - 0.03);
      const double max_hip_y = targets.ankle[s].y() + std::sqrt(reach * reach - dh * dh) + slack;
      root->y() = std::min(root->y(), max_hip_y - (hip.y() - root->y()));
    }
  }
}

// A kick or knee lift so high (the pelvis tilted back) that the hip would flex past its range
// swings the free leg down about the hip's side axis by the excess; a knee turned so far from
// where the pelvis faces that the hip would twist past its range turns back about the
// hip-to-ankle line (which leaves the ankle where it is).
void KeepHipInRange(const Eigen::Quaterniond& pelvis, bool planted, const LegIkSettings& ik,
                    LegIkInput* in, LegIkResult* leg) {
  const int hip_joint = in->side == Side::kLeft ? motion::kLeftHip : motion::kRightHip;
  const Eigen::Vector3d hip = HipPosition(in->side, in->pelvis_position, pelvis);
  const double flexion_excess = HipFlexionDeg(hip_joint, leg->hip) - kHipFlexionMaxDeg;
  if (!planted && flexion_excess > 0.0) {
    const Eigen::Quaterniond down(
        Eigen::AngleAxisd(flexion_excess * kDegrees, pelvis * Eigen::Vector3d::UnitX()));
    in->ankle_target = hip + down * (in->ankle_target - hip);
    in->knee_direction = down * in->knee_direction;
    in->foot_rotation = down * in->foot_rotation;
    *leg = SolveLegIk(*in, ik);
  }
  for (int i = 0; i < 3; ++i) {  // the line is near the thigh, not on it: a step or two more
    const double twist = HipTwistDeg(hip_joint, leg->hip);
    const double twist_excess = std::abs(twist) - kHipTwistMaxDeg;
    if (twist_excess <= 0.0) break;
    const Eigen::Vector3d line = (in->ankle_target - hip).normalized();
    in->knee_direction = Eigen::AngleAxisd(-std::copysign(twist_excess, twist) * kDegrees, line) *
                         in->knee_direction;
    *leg = SolveLegIk(*in, ik);
  }
}

// The hip, knee and ankle rotations of leg `s` (into `r`) that put its ankle on its target.
void SolveLeg(const FrameTargets& targets, int s, const Eigen::Vector3d& root,
              const LegIkSettings& ik, Eigen::Quaterniond* r) {
  const FootState& foot = targets.feet[s];
  LegIkInput in;
  in.side = static_cast<Side>(s);
  in.pelvis_position = root;
  in.pelvis_rotation = targets.pelvis;
  in.ankle_target = targets.ankle[s];
  // A planted knee points over its toes; a lifted one turns halfway back towards where the
  // pelvis faces and up (a kick's chamber), so that neither a turned-out leg nor a foot
  // kicked out in front twists the hip beyond its range.
  const double lifted = std::clamp(foot.Height() / kLiftedKneeHeight, 0.0, 1.0);
  const double facing = (targets.pose.heading + targets.pose.pelvis_yaw) * kDegrees;
  double knee_yaw = foot.yaw + 0.5 * lifted * std::remainder(facing - foot.yaw, 2.0 * M_PI);
  // A foot turned far out (turnout and a swivel) turns the knee only as far as the hip
  // rotates; the ankle turns the rest.
  knee_yaw = facing + std::clamp(std::remainder(knee_yaw - facing, 2.0 * M_PI), -kWidestKneeTurn,
                                 kWidestKneeTurn);
  in.knee_direction =
      (Eigen::AngleAxisd(knee_yaw, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitZ() +
       lifted * Eigen::Vector3d::UnitY())
          .normalized();
  in.foot_rotation = targets.foot_rotation[s];
  LegIkResult leg = SolveLegIk(in, ik);
  KeepHipInRange(targets.pelvis, foot.planted, ik, &in, &leg);
  // An ankle that cannot turn as far as asked turns the foot about the ankle, which would
  // move the point it stands on: move the ankle instead, so that this point stays put.
  if (foot.planted) {
    const Side side = static_cast<Side>(s);
    const bool on_heel = foot.contact == FootContact::kHeel;
    const auto from_ankle = [&](const Eigen::Quaterniond& rotation) {
      return on_heel ? HeelFromAnkle(side, rotation) : ToeFromAnkle(side, rotation);
    };
    const Eigen::Vector3d point = targets.ankle[s] + from_ankle(targets.foot_rotation[s]);
    for (int i = 0; i < kContactIterations; ++i) {
      const Eigen::Vector3d target =
          point - from_ankle(targets.pelvis * leg.hip * leg.knee * leg.ankle);
      if ((target - in.ankle_target).norm() < 1e-6) break;
      in.ankle_target = target;
      leg = SolveLegIk(in, ik);
    }
  }
  r[s == 0 ? motion::kLeftHip : motion::kRightHip] = leg.hip;
  r[s == 0 ? motion::kLeftKnee : motion::kRightKnee] = leg.knee;
  r[s == 0 ? motion::kLeftAnkle : motion::kRightAnkle] = leg.ankle;
}

// The lowest point of foot `s` (of the pose `r`, with joint positions `xyz`): its ball (the toe
// joint) or its heel.
double LowestOf(const Eigen::Quaterniond* r, const double* xyz, int s) {
  using namespace motion;
  const int ankle_joint = s == 0 ? kLeftAnkle : kRightAnkle;
  const Eigen::Quaterniond foot = r[kRoot] * r[s == 0 ? kLeftHip : kRightHip] *
                                  r[s == 0 ? kLeftKnee : kRightKnee] * r[ankle_joint];
  const double heel = xyz[3 * ankle_joint + 1] + HeelFromAnkle(static_cast<Side>(s), foot).y();
  return std::min(heel, xyz[3 * (s == 0 ? kLeftToes : kRightToes) + 1]);
}

// A foot in the air whose ankle could not turn as far as asked (a deep bend, a long step)
// hangs lower than its path: lift it back onto the path, so that it neither dips under the
// floor nor, being the lowest joint, lifts the planted foot off it.
void LiftDippingFoot(const Eigen::Vector3d& root, const LegIkSettings& ik, FrameTargets* targets,
                     Eigen::Quaterniond* r, double* xyz) {
  for (int s = 0; s < 2; ++s) {
    if (targets->feet[s].planted || !targets->feet[1 - s].planted) continue;
    const double dip = (LowestOf(r, xyz, 1 - s) + targets->feet[s].Height()) - LowestOf(r, xyz, s);
    if (dip <= 0.0) continue;
    targets->ankle[s].y() += dip;
    SolveLeg(*targets, s, root, ik, r);
    motion::ForwardKinematicsPose(root, r, xyz);
  }
}

// Both feet planted but one a little higher (its ankle could not tilt as far as the stance
// asks): lower it onto the floor.
void LowerHighPlantedFoot(const Eigen::Vector3d& root, const LegIkSettings& ik,
                          FrameTargets* targets, Eigen::Quaterniond* r, double* xyz) {
  if (!targets->feet[0].planted || !targets->feet[1].planted) return;
  const int high = LowestOf(r, xyz, 0) > LowestOf(r, xyz, 1) ? 0 : 1;
  const double above = LowestOf(r, xyz, high) - LowestOf(r, xyz, 1 - high);
  if (above > 0.0) {
    targets->ankle[high].y() -= above;
    SolveLeg(*targets, high, root, ik, r);
    motion::ForwardKinematicsPose(root, r, xyz);
  }
}

// The rotations of a frame (into `r`) that reach `targets` (whose ankles it may move); returns
// the root position.
Eigen::Vector3d PoseFrame(const DanceSettings& settings, FrameTargets* targets,
                          Eigen::Quaterniond* r) {
  const double floor = settings.floor_height;
  Eigen::Vector3d root = PlacePelvis(*targets, floor);
  LimitRootHeight(*targets, settings.ik, &root);

  r[motion::kRoot] = targets->pelvis;
  SolveLeg(*targets, 0, root, settings.ik, r);
  SolveLeg(*targets, 1, root, settings.ik, r);
  PoseRotations(targets->pose, r);

  double xyz[motion::kJointCount * 3];
  motion::ForwardKinematicsPose(root, r, xyz);
  LiftDippingFoot(root, settings.ik, targets, r, xyz);
  LowerHighPlantedFoot(root, settings.ik, targets, r, xyz);
  // Feet on the floor: put the lowest foot joint where the lowest foot should be.
  const double lowest = std::min(LowestOf(r, xyz, 0), LowestOf(r, xyz, 1));
  const double target =
      floor + std::min(targets->feet[0].Height(), targets->feet[1].Height()) + targets->hop;
  root.y() += target - lowest;
  return root;
}

}  // namespace

double BeatPosition(const std::vector<double>& beats, double t) {
  const std::size_t n = beats.size();
  if (t <= beats.front()) return (t - beats.front()) / (beats[1] - beats[0]);
  if (t >= beats.back()) return (n - 1) + (t - beats.back()) / (beats[n - 1] - beats[n - 2]);
  const std::size_t k =
      static_cast<std::size_t>(std::upper_bound(beats.begin(), beats.end(), t) - beats.begin()) - 1;
  return k + (t - beats[k]) / (beats[k + 1] - beats[k]);
}

Dance SynthesizeDance(const DanceSpec& spec, const DanceSettings& settings) {
  Require(spec.style >= 0 && spec.style < static_cast<int>(DanceStyles().size()),
          ErrorKind::kInvalidInput,
          "synth: dance style " + std::to_string(spec.style) + " does not exist");
  Require(spec.beat_times.size() >= 2, ErrorKind::kInvalidInput,
          "synth: a dance needs at least two beats");
  for (std::size_t i = 1; i < spec.beat_times.size(); ++i) {
    Require(spec.beat_times[i] > spec.beat_times[i - 1], ErrorKind::kInvalidInput,
            "synth: beat times must increase");
  }
  using namespace motion;
  Dance dance;
  dance.dancer = MakeDancer(spec.dancer);
  util::Random random(spec.seed);
  const int frames = static_cast<int>(std::lround(spec.seconds * settings.fps));
  const int beats_needed =
      static_cast<int>(std::ceil(BeatPosition(spec.beat_times, spec.seconds))) + 1;
  Choreography choreography = Choreograph(spec, dance.dancer, std::max(beats_needed, 1), random);
  dance.moves = std::move(choreography.moves);
  const DanceTracks& tracks = choreography.tracks;

  // Slow breathing and head sway, unrelated to the beat, so held poses are not frozen.
  const double breath_phase = random.Uniform(0.0, 2.0 * M_PI);
  const double sway_phase = random.Uniform(0.0, 2.0 * M_PI);

  Motion& m = dance.motion;
  m.fps = settings.fps;
  m.Resize(frames);
  dance.left_contact.assign(frames, 0);
  dance.right_contact.assign(frames, 0);
  for (int f = 0; f < frames; ++f) {
    const double t = f / settings.fps;
    const double beat = BeatPosition(spec.beat_times, t);
    FrameTargets targets =
        TargetsAt(tracks, beat, t, breath_phase, sway_phase, settings.floor_height);
    m.root_positions[f] =
        PoseFrame(settings, &targets, &m.local_rotations[std::size_t(f) * kJointCount]);
    dance.left_contact[f] = targets.feet[0].planted && targets.hop <= 0.0;
    dance.right_contact[f] = targets.feet[1].planted && targets.hop <= 0.0;
  }
  return dance;
}

}  // namespace choreo::synth
