#include "core/synth/dance_synthesizer.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/motion/forward_kinematics.h"
#include "core/synth/dance_moves.h"
#include "core/synth/random.h"

namespace choreo::synth {
namespace {

constexpr double kDegrees = M_PI / 180.0;
constexpr double kStandHeight = 0.95;  // root above the floor with straight legs and flat feet
constexpr double kToeForward = 0.075;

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

Choreography Choreograph(const DanceSpec& spec, const Dancer& dancer, int beats_needed,
                         Random& random) {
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
    if (!basics.empty()) basic = basics[random.Below(static_cast<int>(basics.size()))];
  }

  const MoveSpec* previous = nullptr;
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
      }
      if (std::all_of(w.begin(), w.end(), [](double x) { return x <= 0.0; })) w = weights;
      move = vocabulary[random.Weighted(w)];
    }
    repeats = move == previous ? repeats + 1 : 1;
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
  Random random(spec.seed);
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
  const double floor = settings.floor_height;
  for (int f = 0; f < frames; ++f) {
    const double t = f / settings.fps;
    const double beat = BeatPosition(spec.beat_times, t);
    PoseChannels channels;
    for (int i = 0; i < kPoseChannels; ++i) channels[i] = tracks.pose[i].At(beat);
    Pose pose = FromChannels(channels);
    pose.spine_bend += 0.8 * std::sin(2.0 * M_PI * 0.27 * t + breath_phase);
    pose.neck_twist += 1.5 * std::sin(2.0 * M_PI * 0.19 * t + sway_phase);
    const double heading = pose.heading;
    pose = Clamped(pose);
    pose.heading = heading;
    const double drop = pose.drop + tracks.groove.At(beat);
    const double hop = std::max(0.0, tracks.hop.At(beat));
    const FootState feet[2] = {tracks.feet[0].At(beat), tracks.feet[1].At(beat)};

    const Eigen::Quaterniond pelvis = PelvisRotation(pose);
    Eigen::Quaterniond foot_rotation[2];
    Eigen::Vector3d ankle[2];
    for (int s = 0; s < 2; ++s) {
      foot_rotation[s] = Eigen::AngleAxisd(feet[s].yaw, Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(feet[s].pitch, Eigen::Vector3d::UnitX());
      Eigen::Vector3d toe = feet[s].toe;
      toe.y() += floor;
      ankle[s] = toe - ToeFromAnkle(static_cast<Side>(s), foot_rotation[s]);
    }
    // Pelvis over the feet, towards the one carrying the weight.
    const double blend = 0.2 + 0.6 * pose.weight;
    const Eigen::Vector3d toes = feet[0].toe + blend * (feet[1].toe - feet[0].toe);
    const Eigen::Vector2d offset = RotateHeading(
        Eigen::Vector2d(pose.shift_x, pose.shift_z - kToeForward - 0.3 * drop), heading * kDegrees);
    Eigen::Vector3d root(toes.x() + offset.x(), floor + kStandHeight - drop, toes.z() + offset.y());
    // No higher than the legs reach to the feet on (or near) the floor.
    for (int s = 0; s < 2; ++s) {
      if (feet[s].toe.y() > 0.03) continue;
      const Side side = static_cast<Side>(s);
      const double reach = 0.999 * LegLength(side, settings.ik.min_knee_deg);
      const Eigen::Vector3d hip = HipPosition(side, root, pelvis);
      const double dh = std::hypot(hip.x() - ankle[s].x(), hip.z() - ankle[s].z());
      if (dh < reach) {
        const double max_hip_y = ankle[s].y() + std::sqrt(reach * reach - dh * dh);
        root.y() = std::min(root.y(), max_hip_y - (hip.y() - root.y()));
      }
    }

    Eigen::Quaterniond* r = &m.local_rotations[std::size_t(f) * kJointCount];
    r[kRoot] = pelvis;
    for (int s = 0; s < 2; ++s) {
      LegIkInput in;
      in.side = static_cast<Side>(s);
      in.pelvis_position = root;
      in.pelvis_rotation = pelvis;
      in.ankle_target = ankle[s];
      in.knee_direction =
          Eigen::AngleAxisd(feet[s].yaw, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitZ();
      in.foot_rotation = foot_rotation[s];
      const LegIkResult leg = SolveLegIk(in, settings.ik);
      r[s == 0 ? kLeftHip : kRightHip] = leg.hip;
      r[s == 0 ? kLeftKnee : kRightKnee] = leg.knee;
      r[s == 0 ? kLeftAnkle : kRightAnkle] = leg.ankle;
    }
    PoseRotations(pose, r);

    // Feet on the floor: put the lowest foot joint where the lowest foot should be.
    double xyz[kJointCount * 3];
    ForwardKinematicsPose(root, r, xyz);
    double lowest = xyz[3 * kLeftAnkle + 1];
    for (int j : {kRightAnkle, kLeftToes, kRightToes}) lowest = std::min(lowest, xyz[3 * j + 1]);
    const double target = floor + std::min(feet[0].toe.y(), feet[1].toe.y()) + hop;
    root.y() += target - lowest;
    m.root_positions[f] = root;
    dance.left_contact[f] = feet[0].planted && hop <= 0.0;
    dance.right_contact[f] = feet[1].planted && hop <= 0.0;
  }
  return dance;
}

}  // namespace choreo::synth
