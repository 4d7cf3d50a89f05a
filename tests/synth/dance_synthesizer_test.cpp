// The dance synthesizer: kinematic accents on the music's beats (a BeatAlign score well above a
// half-beat-shifted baseline), feet on the floor without sliding, human joint limits,
// determinism, several different dances per song, and dance styles that follow the music style.
#include "synth/dance_synthesizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.h"
#include "core/metrics/beat_align.h"
#include "core/metrics/kinematic_beats.h"
#include "core/motion/forward_kinematics.h"
#include "synth/corpus_plan.h"
#include "synth/dance_moves.h"
#include "synth/joint_limits.h"
#include "synth/leg_ik.h"
#include "synth/music_style.h"

namespace choreo::synth {
namespace {

using motion::JointPositions;

constexpr double kSeconds = 12.0;

std::vector<double> BeatGrid(double bpm, double first, double seconds) {
  std::vector<double> beats;
  for (int k = 0;; ++k) {
    const double t = first + k * 60.0 / bpm;
    if (t >= seconds) break;
    beats.push_back(t);
  }
  return beats;
}

DanceSpec Spec(int style, bool basic, int dancer, std::uint64_t seed, int digit = -1) {
  const MusicStyle& ms = MusicStyles()[style];
  DanceSpec spec;
  spec.style = style;
  spec.beat_times = BeatGrid(ms.TempoForDigit(digit >= 0 ? digit : style % 6), 0.4, kSeconds);
  spec.beats_per_bar = ms.beats_per_bar;
  spec.seconds = kSeconds;
  spec.basic = basic;
  spec.dancer = dancer;
  spec.seed = seed;
  return spec;
}

// scipy.ndimage.gaussian_filter1d(x, sigma) with mode 'reflect' and truncate 4.
std::vector<double> GaussianFilter(const std::vector<double>& x, double sigma) {
  const int radius = static_cast<int>(4.0 * sigma + 0.5);
  std::vector<double> w(2 * radius + 1);
  double sum = 0.0;
  for (int i = -radius; i <= radius; ++i)
    sum += w[i + radius] = std::exp(-0.5 * i * i / (sigma * sigma));
  const int n = static_cast<int>(x.size());
  auto at = [&](int i) {
    while (i < 0 || i >= n) i = i < 0 ? -i - 1 : 2 * n - i - 1;
    return x[i];
  };
  std::vector<double> y(n);
  for (int i = 0; i < n; ++i) {
    double acc = 0.0;
    for (int k = -radius; k <= radius; ++k) acc += w[k + radius] * at(i + k);
    y[i] = acc / sum;
  }
  return y;
}

// Bailando's kinematic beats: strict local minima of the smoothed mean joint speed.
std::vector<int> KinematicBeats(const JointPositions& p) {
  std::vector<double> speed(p.frames - 1);
  for (int t = 0; t + 1 < p.frames; ++t) {
    double s = 0.0;
    for (int j = 0; j < motion::kJointCount; ++j) s += (p.At(t + 1, j) - p.At(t, j)).norm();
    speed[t] = s / motion::kJointCount;
  }
  const std::vector<double> smooth = GaussianFilter(speed, 5.0);
  std::vector<int> beats;
  for (int t = 1; t + 1 < static_cast<int>(smooth.size()); ++t) {
    if (smooth[t] < smooth[t - 1] && smooth[t] < smooth[t + 1]) beats.push_back(t);
  }
  return beats;
}

// Bailando's BeatAlign: mean over music beats of exp(-(distance to the nearest dance beat)^2 / 18).
double BeatAlign(const std::vector<int>& music, const std::vector<int>& dance) {
  if (music.empty() || dance.empty()) return 0.0;
  double score = 0.0;
  for (int b : music) {
    int best = 1 << 20;
    for (int d : dance) best = std::min(best, std::abs(d - b));
    score += std::exp(-double(best) * best / 18.0);
  }
  return score / music.size();
}

std::vector<int> MusicBeatFrames(const std::vector<double>& beats, double shift_beats, int frames) {
  const double period = beats[1] - beats[0];
  std::vector<int> out;
  for (double b : beats) {
    const int f = static_cast<int>(std::lround((b + shift_beats * period) * 60.0));
    if (f < frames - 1) out.push_back(f);
  }
  return out;
}

TEST(SynthDanceSynthesizer, KinematicAccentsSitOnTheBeats) {
  for (int style = 0; style < int(DanceStyles().size()); ++style) {
    for (bool basic : {true, false}) {
      SCOPED_TRACE(std::string(DanceStyles()[style].genre) + (basic ? " sBM" : " sFM"));
      const DanceSpec spec = Spec(style, basic, 3 * style + 1, 7 + style);
      const Dance dance = SynthesizeDance(spec);
      const JointPositions p = motion::ForwardKinematics(dance.motion);
      const std::vector<int> kinematic = KinematicBeats(p);
      const double aligned = BeatAlign(MusicBeatFrames(spec.beat_times, 0.0, p.frames), kinematic);
      const double shifted = BeatAlign(MusicBeatFrames(spec.beat_times, 0.5, p.frames), kinematic);
      EXPECT_GT(aligned, 0.6);
      EXPECT_GT(aligned, shifted + 0.4) << "beat-aligned " << aligned << ", shifted " << shifted;
    }
  }
}

// The project's own BeatAlign (core/metrics, Bailando's direction) of every style's dances on
// their music: at least AIST++'s published 0.24-0.28 with a margin (the realism target is >= 0.30).
TEST(SynthDanceSynthesizer, BeatAlignOnTheirOwnMusicIsAtLeastAistppLevel) {
  for (int style = 0; style < int(DanceStyles().size()); ++style) {
    for (bool basic : {true, false}) {
      SCOPED_TRACE(std::string(DanceStyles()[style].genre) + (basic ? " sBM" : " sFM"));
      const DanceSpec spec = Spec(style, basic, 3 * style + 2, 31 + style);
      const JointPositions p = motion::ForwardKinematics(SynthesizeDance(spec).motion);
      const std::vector<int> music =
          metrics::BeatsBefore(MusicBeatFrames(spec.beat_times, 0.0, p.frames), p.frames - 1);
      EXPECT_GE(metrics::BeatAlignScore(music, metrics::DetectKinematicBeats(p).beats), 0.30);
    }
  }
}

// The two points a foot stands on, world positions per frame: the ball (SMPL's toe joint) and
// the heel (from the ankle and the foot's global rotation, as the synthesizer defines it).
struct FootPoints {
  std::vector<Eigen::Vector3d> ball[2], heel[2];  // Side order
};
FootPoints PointsOf(const motion::Motion& m, const JointPositions& p) {
  using namespace motion;
  FootPoints points;
  for (int s = 0; s < 2; ++s) {
    const int chain[4] = {kRoot, s == 0 ? kLeftHip : kRightHip, s == 0 ? kLeftKnee : kRightKnee,
                          s == 0 ? kLeftAnkle : kRightAnkle};
    for (int f = 0; f < p.frames; ++f) {
      Eigen::Quaterniond foot = Eigen::Quaterniond::Identity();
      for (int j : chain) foot = foot * m.Rotation(f, j);
      points.heel[s].push_back(p.At(f, chain[3]) + HeelFromAnkle(static_cast<Side>(s), foot));
      points.ball[s].push_back(p.At(f, s == 0 ? kLeftToes : kRightToes));
    }
  }
  return points;
}

// Real dancers' supporting feet roll and turn (heel raises, pivots on the ball, swivels on the
// heel), so the rule is about the points that touch the floor: a foot stands on its ball or its
// heel, nothing of it goes under the floor, and a point on the floor does not slide.
TEST(SynthDanceSynthesizer, FeetStayOnTheFloorAndTheirContactPointsDoNotSlide) {
  using namespace motion;
  for (int style = 0; style < int(DanceStyles().size()); ++style) {
    for (bool basic : {true, false}) {
      SCOPED_TRACE(std::string(DanceStyles()[style].genre) + (basic ? " sBM" : " sFM"));
      DanceSettings settings;
      settings.floor_height = 0.25;  // any floor: the dancer stands on it
      const DanceSpec spec = Spec(style, basic, 3 * style + 2, 70 + style);
      const Dance dance = SynthesizeDance(spec, settings);
      const JointPositions p = ForwardKinematics(dance.motion);
      const FootPoints points = PointsOf(dance.motion, p);
      const double floor = settings.floor_height;
      const auto lowest_of = [&](int s, int f) {
        return std::min(points.ball[s][f].y(), points.heel[s][f].y());
      };
      // Frames of the dance's hops: the only time both feet may leave the floor.
      std::vector<char> hopping(p.frames, 0);
      for (const PlacedMove& m : dance.moves) {
        if (m.name != "hop") continue;
        for (int f = 0; f < p.frames; ++f) {
          const double beat = BeatPosition(spec.beat_times, f / 60.0);
          hopping[f] |= beat >= m.start_beat && beat <= m.start_beat + m.beats;
        }
      }
      int on_floor = 0, airborne = 0;
      for (int f = 0; f < p.frames; ++f) {
        double lowest = std::min(lowest_of(0, f), lowest_of(1, f));
        for (int j : {kLeftAnkle, kRightAnkle}) lowest = std::min(lowest, p.At(f, j).y());
        ASSERT_GT(lowest, floor - 1e-4) << "a foot is under the floor at frame " << f;
        if (lowest < floor + 1e-4) ++on_floor;
        if (lowest > floor + 0.01) {
          ++airborne;
          EXPECT_TRUE(hopping[f]) << "both feet off the floor outside a hop at frame " << f;
        }
        // A planted foot (as the synthesizer says) stands on its ball or its heel.
        for (int s = 0; s < 2; ++s) {
          const bool planted = (s == 0 ? dance.left_contact : dance.right_contact)[f];
          if (planted) {
            EXPECT_NEAR(lowest_of(s, f), floor, 1e-4) << f;
          }
        }
      }
      const int hop_frames = static_cast<int>(std::count(hopping.begin(), hopping.end(), 1));
      EXPECT_GT(on_floor, 0.9 * (p.frames - hop_frames)) << "frames with a foot on the floor";
      EXPECT_LT(airborne, 0.12 * p.frames) << "frames in the air (hops)";
      // No sliding, measured on the geometry alone: a ball or heel within 1 cm of the floor in
      // two consecutive frames moves less than 2 mm sideways (0.12 m/s).
      for (int s = 0; s < 2; ++s) {
        for (const auto* track : {&points.ball[s], &points.heel[s]}) {
          for (int f = 1; f < p.frames; ++f) {
            const Eigen::Vector3d a = (*track)[f - 1], b = (*track)[f];
            if (a.y() > floor + 0.01 || b.y() > floor + 0.01) continue;
            EXPECT_LT(std::hypot(a.x() - b.x(), a.z() - b.z()), 0.002)
                << (track == &points.ball[s] ? "ball" : "heel") << " of foot " << s
                << " slides at frame " << f;
          }
        }
      }
    }
  }
}

// ... and they do roll and turn: in most styles' free dances a foot stands still on its ball
// while its heel moves (a heel raise, a pivot), and feet also swivel on the heel (the ball moves).
TEST(SynthDanceSynthesizer, SupportingFeetRollAndTurnAboutTheirContactPoint) {
  int swivelling = 0, rolling = 0;
  for (int style = 0; style < int(DanceStyles().size()); ++style) {
    const Dance dance = SynthesizeDance(Spec(style, false, 3 * style + 1, 170 + style));
    const JointPositions p = motion::ForwardKinematics(dance.motion);
    const FootPoints points = PointsOf(dance.motion, p);
    const double floor = DanceSettings{}.floor_height;
    int on_heel = 0, on_ball = 0;  // foot-frames
    for (int s = 0; s < 2; ++s) {
      for (int f = 1; f < p.frames; ++f) {
        const auto speed = [&](const std::vector<Eigen::Vector3d>& track) {
          return (track[f] - track[f - 1]).norm() * 60.0;
        };
        const auto down = [&](const std::vector<Eigen::Vector3d>& track) {
          return track[f].y() < floor + 1e-4 && speed(track) < 0.01;
        };
        on_heel += down(points.heel[s]) && speed(points.ball[s]) > 0.2;
        on_ball += down(points.ball[s]) && speed(points.heel[s]) > 0.2;
      }
    }
    swivelling += on_heel >= 10;
    rolling += on_ball >= 10;
  }
  // Most moves sit in a squat (heels up), where a free foot turns on its ball instead.
  EXPECT_GE(swivelling, 1) << "of 10 styles swivel on the heel";
  EXPECT_GE(rolling, 6) << "of 10 styles roll or pivot on the ball";
}

TEST(SynthDanceSynthesizer, JointAnglesStayWithinHumanLimits) {
  for (int style = 0; style < int(DanceStyles().size()); ++style) {
    for (bool basic : {true, false}) {
      SCOPED_TRACE(std::string(DanceStyles()[style].genre) + (basic ? " sBM" : " sFM"));
      const Dance dance = SynthesizeDance(Spec(style, basic, 3 * style + 3, 700 + style));
      dance.motion.Validate("synthetic dance", 1e-9);
      const auto violations = FindJointLimitViolations(dance.motion);
      EXPECT_TRUE(violations.empty())
          << violations.size() << " violations, the first: " << Describe(violations[0]);
    }
  }
}

// Dances of the AIST++-sized plan that left the hip's range before the legs were kept inside it
// (bench_synth --joint-limits): a knee lift, a kick out of a turn, ballet's port de bras lifting
// the free leg (flexion past 125 deg), and house jacking on a turned-out planted foot (twist).
TEST(SynthDanceSynthesizer, HighLegsAndTurnedKneesStayWithinTheHipsRange) {
  CorpusPlanSettings settings;
  settings.songs = 60, settings.dances_per_song = 23, settings.seconds = 13, settings.seed = 7;
  const CorpusPlan plan = PlanCorpus(settings);
  const std::set<std::string> names = {"gMH_sFM_cAll_d12_mMH0_ch18", "gJS_sFM_cAll_d25_mJS1_ch10",
                                       "gJB_sBM_cAll_d28_mJB3_ch07", "gHO_sBM_cAll_d17_mHO3_ch11"};
  int checked = 0;
  for (const DancePlan& planned : plan.dances) {
    if (names.count(planned.name) == 0) continue;
    SCOPED_TRACE(planned.name);
    const Song song = SynthesizeSong(plan.songs[std::size_t(planned.song)].spec);
    const Dance dance =
        SynthesizeDance(PlannedDanceSpec(plan, planned, song.beat_times, song.beats_per_bar));
    const auto violations = FindJointLimitViolations(dance.motion);
    EXPECT_TRUE(violations.empty())
        << violations.size() << " violations, the first: " << Describe(violations[0]);
    ++checked;
  }
  EXPECT_EQ(checked, 4);
}

TEST(SynthDanceSynthesizer, DeterministicForASeed) {
  const Dance a = SynthesizeDance(Spec(0, false, 2, 123));
  const Dance b = SynthesizeDance(Spec(0, false, 2, 123));
  const Dance c = SynthesizeDance(Spec(0, false, 2, 124));
  ASSERT_EQ(a.motion.FrameCount(), static_cast<int>(kSeconds * 60));
  EXPECT_EQ(a.motion.fps, 60.0);
  bool identical = true, differs = false;
  for (int f = 0; f < a.motion.FrameCount(); ++f) {
    identical &= a.motion.root_positions[f] == b.motion.root_positions[f];
    differs |= (a.motion.root_positions[f] - c.motion.root_positions[f]).norm() > 1e-3;
    for (int j = 0; j < motion::kJointCount; ++j) {
      identical &= a.motion.Rotation(f, j).coeffs() == b.motion.Rotation(f, j).coeffs();
    }
  }
  EXPECT_TRUE(identical);
  EXPECT_TRUE(differs);
}

TEST(SynthDanceSynthesizer, SeveralDancersMakeDifferentDancesToOneSong) {
  const Dance a = SynthesizeDance(Spec(5, false, 16, 1));
  const Dance b = SynthesizeDance(Spec(5, false, 17, 2));
  const JointPositions pa = motion::ForwardKinematics(a.motion),
                       pb = motion::ForwardKinematics(b.motion);
  double distance = 0.0;
  for (int f = 0; f < pa.frames; ++f) {
    for (int j = 0; j < motion::kJointCount; ++j) {
      // Relative to the root, so where they stand does not count.
      distance += ((pa.At(f, j) - pa.At(f, 0)) - (pb.At(f, j) - pb.At(f, 0))).norm();
    }
  }
  EXPECT_GT(distance / (pa.frames * motion::kJointCount), 0.05) << "mean joint distance, metres";
  std::vector<std::string_view> ma, mb;
  for (const auto& m : a.moves) ma.push_back(m.name);
  for (const auto& m : b.moves) mb.push_back(m.name);
  EXPECT_NE(ma, mb);
}

TEST(SynthDanceSynthesizer, MovesComeFromTheStyleVocabulary) {
  for (int style = 0; style < int(DanceStyles().size()); ++style) {
    const DanceStyle& ds = DanceStyles()[style];
    std::set<std::string_view> vocabulary;
    for (const auto& [name, weight] : ds.moves) vocabulary.insert(name);
    for (bool basic : {true, false}) {
      const DanceSpec spec = Spec(style, basic, 3 * style + 1, 5);
      const Dance dance = SynthesizeDance(spec);
      std::set<std::string_view> used;
      int beat = 0;
      for (const PlacedMove& m : dance.moves) {
        EXPECT_TRUE(vocabulary.count(m.name)) << ds.genre << " used " << m.name;
        EXPECT_EQ(m.start_beat, beat);
        EXPECT_EQ(m.beats % spec.beats_per_bar == 0 || spec.beats_per_bar == 4, true) << m.name;
        beat += m.beats;
        used.insert(m.name);
      }
      EXPECT_GE(beat, static_cast<int>(spec.beat_times.size())) << "the moves cover every beat";
      if (basic) {
        EXPECT_EQ(used.size(), 1u) << ds.genre << ": a basic dance repeats one move";
      } else {
        EXPECT_GE(used.size(), 3u) << ds.genre << ": a free dance mixes moves";
      }
    }
  }
}

// Per-dance motion features: the posture (mean position of each joint relative to the pelvis,
// in the pelvis' heading frame) and how much each joint moves (log of its mean speed).
std::vector<double> MotionFeatures(const motion::Motion& m) {
  const JointPositions p = motion::ForwardKinematics(m);
  std::vector<double> features(motion::kJointCount * 4, 0.0);
  for (int f = 1; f < p.frames; ++f) {
    const Eigen::Vector3d forward = m.Rotation(f, motion::kRoot) * Eigen::Vector3d::UnitZ();
    const double yaw = std::atan2(forward.x(), forward.z());
    const Eigen::Matrix3d unturn =
        Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
    for (int j = 0; j < motion::kJointCount; ++j) {
      const Eigen::Vector3d local = unturn * (p.At(f, j) - p.At(f, 0));
      for (int k = 0; k < 3; ++k) features[4 * j + k] += local[k] / (p.frames - 1);
      features[4 * j + 3] += (p.At(f, j) - p.At(f - 1, j)).norm() * 60.0 / (p.frames - 1);
    }
  }
  for (int j = 0; j < motion::kJointCount; ++j)
    features[4 * j + 3] = std::log(features[4 * j + 3] + 1e-3);
  return features;
}

TEST(SynthDanceSynthesizer, MusicStylePredictsDanceStyle) {
  // Three dances per style by different dancers, seeds and tempos: each dance's nearest
  // neighbour (z-scored motion features) is a dance of the same style.
  const int styles = static_cast<int>(DanceStyles().size());
  std::vector<std::vector<double>> features;
  std::vector<int> labels;
  for (int style = 0; style < styles; ++style) {
    for (int k = 0; k < 3; ++k) {
      features.push_back(MotionFeatures(
          SynthesizeDance(Spec(style, k == 0, 3 * style + 1 + k, 900 + 10 * style + k, 2 * k))
              .motion));
      labels.push_back(style);
    }
  }
  const std::size_t dims = features[0].size();
  for (std::size_t d = 0; d < dims; ++d) {
    double mean = 0.0, var = 0.0;
    for (const auto& f : features) mean += f[d] / features.size();
    for (const auto& f : features) var += (f[d] - mean) * (f[d] - mean) / features.size();
    for (auto& f : features) f[d] = (f[d] - mean) / std::sqrt(var + 1e-12);
  }
  int correct = 0;
  for (std::size_t i = 0; i < features.size(); ++i) {
    std::size_t best = i == 0 ? 1 : 0;
    double best_distance = 1e300;
    for (std::size_t j = 0; j < features.size(); ++j) {
      if (j == i) continue;
      double d = 0.0;
      for (std::size_t k = 0; k < dims; ++k) d += std::pow(features[i][k] - features[j][k], 2);
      if (d < best_distance) best_distance = d, best = j;
    }
    correct += labels[best] == labels[i];
  }
  EXPECT_GE(correct, 22) << "of 30 dances, nearest neighbour of the same style (chance: about 2)";
}

TEST(SynthDanceSynthesizer, RejectsWhatItCannotDance) {
  DanceSpec spec = Spec(0, false, 1, 1);
  spec.style = 99;
  EXPECT_THROW(SynthesizeDance(spec), Error);
  spec = Spec(0, false, 1, 1);
  spec.beat_times = {0.5};
  EXPECT_THROW(SynthesizeDance(spec), Error);
  spec.beat_times = {0.5, 0.4};
  EXPECT_THROW(SynthesizeDance(spec), Error);
}

TEST(SynthDanceSynthesizer, BeatPositionInterpolatesAndExtrapolates) {
  const std::vector<double> beats = {1.0, 1.5, 2.5};
  EXPECT_DOUBLE_EQ(BeatPosition(beats, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(BeatPosition(beats, 1.25), 0.5);
  EXPECT_DOUBLE_EQ(BeatPosition(beats, 2.0), 1.5);
  EXPECT_DOUBLE_EQ(BeatPosition(beats, 0.5), -1.0);
  EXPECT_DOUBLE_EQ(BeatPosition(beats, 3.5), 3.0);
}

}  // namespace
}  // namespace choreo::synth
