// DP solver (Eq. 12): optimal where the recursion is exact, consistent with the definition,
// beam within 1% of exact, and byte-identical at any thread count.
#include "search/dp_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>

#include "core/error.h"
#include "core/parallel.h"
#include "tests/support/synthetic_dp.h"

namespace choreo::search {
namespace {

// The paper's recursion in exact mode (one candidate per input segment, no stretch cost).
DpSettings Exact(double lambda = 1.0) {
  DpSettings s;
  s.beam = 0;
  s.lambda = lambda;
  s.beat_multiples = false;
  s.stretch_weight = 0.0;
  return s;
}

// The default settings (beat multiples, stretch cost) in exact mode.
DpSettings ExactMultiples(double lambda = 1.0) {
  DpSettings s;
  s.beam = 0;
  s.lambda = lambda;
  return s;
}

// The continuation of every synthetic candidate: the next one of its track.
std::vector<int> Continuations(const SyntheticDp& dp) {
  const int C = dp.problem.candidates;
  std::vector<int> next(C, -1);
  for (int c = 0; c + 1 < C; ++c) {
    if (dp.tracks[c + 1] == dp.tracks[c]) next[c] = c + 1;
  }
  return next;
}

bool Fits(const DpSettings& s, double stretch) {
  return stretch >= s.min_stretch && stretch <= s.max_stretch;
}

// The cheapest of every path of units (singles, double-time pairs, half-time pairs), by the
// definition.
double BruteForceUnits(const DpProblem& p, const DpSettings& s, std::vector<int>* best_path,
                       bool multiples = true) {
  const int C = p.candidates;
  std::vector<int> path(p.steps, 0);
  double best = INFINITY;
  std::function<void(int)> visit = [&](int i) {
    if (i == p.steps) {
      const double c = EvaluatePathCost(p, s, path);
      if (c < best) {
        best = c;
        *best_path = path;
      }
      return;
    }
    for (int j = 0; j < C; ++j) {
      const int L = p.input_lengths[i];
      if (Fits(s, double(L) / p.candidate_lengths[j])) {
        path[i] = EncodeUnit(UnitKind::kSingle, j, C);
        visit(i + 1);
      }
      if (!multiples) continue;
      // Multiples where they fit better than the candidate alone (DpSettings).
      const double single = std::abs(std::log(double(L) / p.candidate_lengths[j]));
      const auto better = [&](double stretch) {
        return Fits(s, stretch) && std::abs(std::log(stretch)) < single;
      };
      const int next = p.continuation[j];
      if (next >= 0 && better(double(L) / (p.candidate_lengths[j] + p.candidate_lengths[next]))) {
        path[i] = EncodeUnit(UnitKind::kDoubleTime, j, C);
        visit(i + 1);
      }
      if (i + 1 < p.steps && better(double(L + p.input_lengths[i + 1]) / p.candidate_lengths[j])) {
        path[i] = EncodeUnit(UnitKind::kHalfTimeFirst, j, C);
        path[i + 1] = EncodeUnit(UnitKind::kHalfTimeSecond, j, C);
        visit(i + 2);
      }
    }
  };
  visit(0);
  return best;
}

// The cheapest of all C^M paths of single candidates, by the definition.
double BruteForce(const DpProblem& p, const DpSettings& s, std::vector<int>* best_path) {
  return BruteForceUnits(p, s, best_path, /*multiples=*/false);
}

SyntheticDpSettings Small(int steps, int candidates, int per_track, std::uint64_t seed) {
  SyntheticDpSettings s;
  s.steps = steps;
  s.candidates = candidates;
  s.segments_per_track = per_track;
  s.bins = 6;
  s.seed = seed;
  return s;
}

// Instances with the default shape (32 bins, tracks of 25 segments).
SyntheticDpSettings Medium(int steps, int candidates, std::uint64_t seed) {
  SyntheticDpSettings s;
  s.steps = steps;
  s.candidates = candidates;
  s.seed = seed;
  return s;
}

TEST(DpSolver, PoseOnlyDpIsTheGlobalOptimum) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SyntheticDp dp;
    MakeSyntheticDp(Small(4, 8, 4, seed), 1e-3, &dp);
    std::vector<int> truth;
    const double best = BruteForce(dp.problem, Exact(0.0), &truth);
    const DpSolution solution = SolveDp(dp.problem, Exact(0.0));
    EXPECT_NEAR(solution.cost, best, 1e-6 * (1 + best)) << "seed " << seed;
    EXPECT_NEAR(EvaluatePathCost(dp.problem, Exact(0.0), solution.path), best, 1e-6 * (1 + best));
  }
}

TEST(DpSolver, TwoStepsWithTheMusicTermAreTheGlobalOptimum) {
  // With two steps every state's history is a single choice, so Eq. 12 is exact.
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SyntheticDp dp;
    MakeSyntheticDp(Small(2, 12, 4, seed), 1e-3, &dp);
    for (double lambda : {0.3, 1.0, 5.0}) {
      std::vector<int> truth;
      const double best = BruteForce(dp.problem, Exact(lambda), &truth);
      const DpSolution solution = SolveDp(dp.problem, Exact(lambda));
      EXPECT_NEAR(solution.cost, best, 1e-5 * (1 + best)) << "seed " << seed << " l " << lambda;
    }
  }
}

TEST(DpSolver, ReportedCostIsTheCostOfTheReturnedPath) {
  SyntheticDp dp;
  MakeSyntheticDp(Small(30, 60, 10, 7), 1e-3, &dp);
  for (int beam : {0, 4}) {
    DpSettings s = Exact(2.0);
    s.beam = beam;
    const DpSolution solution = SolveDp(dp.problem, s);
    ASSERT_EQ(solution.path.size(), 30u);
    const double evaluated = EvaluatePathCost(dp.problem, s, solution.path);
    EXPECT_NEAR(solution.cost, evaluated, 1e-4 * evaluated);
    EXPECT_DOUBLE_EQ(solution.step_costs.back(), evaluated);
    for (std::size_t i = 1; i < solution.step_costs.size(); ++i) {
      EXPECT_GE(solution.step_costs[i], solution.step_costs[i - 1]);
    }
  }
}

// The default beam against exact mode, with the paper's recursion and with beat multiples.
void ExpectBeamWithinOnePercent(bool multiples, int max_candidates) {
  double worst = 0.0;
  for (double lambda : {0.3, 1.0, 3.0}) {
    for (int candidates : {60, 150, 300}) {
      if (candidates > max_candidates) continue;
      for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        SyntheticDpSettings settings = Medium(40, candidates, seed * 31 + candidates);
        settings.segments_per_track = 20;
        SyntheticDp dp;
        MakeSyntheticDp(settings, 1e-3, &dp);
        const std::vector<int> next = Continuations(dp);
        dp.problem.continuation = next.data();
        DpSettings exact_settings = multiples ? ExactMultiples(lambda) : Exact(lambda);
        DpSettings beam_settings = exact_settings;
        beam_settings.beam = DpSettings{}.beam;  // the default beam
        const DpSolution exact = SolveDp(dp.problem, exact_settings);
        const DpSolution beam = SolveDp(dp.problem, beam_settings);
        const double gap = (beam.cost - exact.cost) / exact.cost;
        worst = std::max(worst, gap);
        EXPECT_LE(gap, 0.01) << candidates << " candidates, seed " << settings.seed << ", lambda "
                             << lambda << (multiples ? ", beat multiples" : "");
        EXPECT_LT(beam.evaluated, exact.evaluated);
      }
    }
  }
  ::testing::Test::RecordProperty("worst_beam_gap", std::to_string(worst));
}

TEST(DpSolver, BeamStaysWithinOnePercentOfExact) {
  ExpectBeamWithinOnePercent(false, 300);
}

TEST(DpSolver, BeamStaysWithinOnePercentOfExactWithBeatMultiples) {
  ExpectBeamWithinOnePercent(true, 150);
}

TEST(DpSolver, BeatMultiplesDpIsTheGlobalOptimumOfUnitPaths) {
  // Pose only (the recursion is exact then) and two steps with the music term (every state's
  // history is one choice), against every path of units.
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    for (const int steps : {2, 4}) {
      SyntheticDp dp;
      MakeSyntheticDp(Small(steps, 8, 4, seed), 1e-3, &dp);
      // Half the beats twice as long, so half time and double time both fit somewhere.
      for (int i = 0; i < steps; i += 2) dp.input_lengths[i] *= 2;
      const std::vector<int> next = Continuations(dp);
      dp.problem.continuation = next.data();
      const DpSettings s = ExactMultiples(steps == 2 ? 1.0 : 0.0);
      std::vector<int> truth;
      const double best = BruteForceUnits(dp.problem, s, &truth);
      const DpSolution solution = SolveDp(dp.problem, s);
      EXPECT_NEAR(solution.cost, best, 1e-5 * (1 + best)) << "seed " << seed << ", " << steps;
      EXPECT_NEAR(EvaluatePathCost(dp.problem, s, solution.path), best, 1e-5 * (1 + best));
    }
  }
}

TEST(DpSolver, HalfAndDoubleTimeKeepTheStretchNearOne) {
  // Candidates of 30 frames; the song's beats 60 frames (half the tempo) or 15 (double): one
  // source beat per song beat would be stretched 2x or 0.5x, the multiples fit exactly.
  for (const int beat : {60, 15}) {
    SyntheticDp dp;
    MakeSyntheticDp(Medium(24, 120, 3), 1e-3, &dp);
    for (int& l : dp.candidate_lengths) l = 30;
    for (int& l : dp.input_lengths) l = beat;
    const std::vector<int> next = Continuations(dp);
    dp.problem.continuation = next.data();
    for (const int beam : {0, 24}) {
      DpSettings s = ExactMultiples();
      s.beam = beam;
      s.stretch_weight = 5.0;  // outweighs the pose term of the jumps the pairs take
      const DpSolution solution = SolveDp(dp.problem, s);
      for (int i = 0; i < dp.problem.steps; ++i) {
        const Unit u = DecodeUnit(solution.path[i], dp.problem.candidates);
        EXPECT_EQ(u.kind == UnitKind::kDoubleTime, beat == 60) << "beat " << beat << ", step " << i;
        EXPECT_EQ(u.kind == UnitKind::kHalfTimeFirst || u.kind == UnitKind::kHalfTimeSecond,
                  beat == 15)
            << "beat " << beat << ", step " << i;
      }
    }
  }
}

TEST(DpSolver, StretchCostPrefersTheLeastStretchedCandidates) {
  SyntheticDp dp;
  MakeSyntheticDp(Medium(30, 200, 21), 1e-3, &dp);
  const auto mean_log_stretch = [&](const std::vector<int>& path) {
    double sum = 0.0;
    for (int i = 0; i < dp.problem.steps; ++i) {
      sum += std::abs(std::log(double(dp.input_lengths[i]) / dp.candidate_lengths[path[i]]));
    }
    return sum / dp.problem.steps;
  };
  DpSettings weighted = Exact();
  weighted.stretch_weight = 5.0;
  const DpSolution plain = SolveDp(dp.problem, Exact());
  const DpSolution stretched = SolveDp(dp.problem, weighted);
  EXPECT_LT(mean_log_stretch(stretched.path), mean_log_stretch(plain.path));
  EXPECT_NEAR(EvaluatePathCost(dp.problem, weighted, stretched.path), stretched.cost,
              1e-4 * stretched.cost);
}

TEST(DpSolver, PathsTheUnitsDoNotAllowAreRejected) {
  SyntheticDp dp;
  MakeSyntheticDp(Small(4, 8, 4, 1), 1e-3, &dp);
  const int C = dp.problem.candidates;
  const std::vector<int> next = Continuations(dp);
  dp.problem.continuation = next.data();
  const DpSettings s = ExactMultiples();
  const int half = EncodeUnit(UnitKind::kHalfTimeFirst, 2, C);
  const int other_half = EncodeUnit(UnitKind::kHalfTimeSecond, 3, C);
  EXPECT_THROW(EvaluatePathCost(dp.problem, s, {0, half, other_half, 0}), Error);
  EXPECT_THROW(EvaluatePathCost(dp.problem, s, {0, 1, 2, half}), Error);
  EXPECT_THROW(EvaluatePathCost(dp.problem, s, {0, other_half, 2, 3}), Error);
  EXPECT_THROW(EvaluatePathCost(dp.problem, s, {0, EncodeUnit(UnitKind::kDoubleTime, 3, C), 2, 3}),
               Error);  // candidate 3 ends its track of 4
  EXPECT_THROW(EvaluatePathCost(dp.problem, Exact(), {0, half, 1, 2}), Error);  // no multiples
}

TEST(DpSolver, BeamAsWideAsThePoolIsExact) {
  SyntheticDp dp;
  MakeSyntheticDp(Small(20, 40, 10, 3), 1e-3, &dp);
  const DpSolution exact = SolveDp(dp.problem, Exact());
  DpSettings wide = Exact();
  wide.beam = 40;
  const DpSolution beam = SolveDp(dp.problem, wide);
  EXPECT_EQ(beam.path, exact.path);
  EXPECT_EQ(beam.cost, exact.cost);
}

TEST(DpSolver, ByteIdenticalAtAnyThreadCountAndGrain) {
  SyntheticDp dp;
  MakeSyntheticDp(Medium(30, 250, 99), 1e-3, &dp);
  const std::vector<int> next = Continuations(dp);
  dp.problem.continuation = next.data();
  for (int beam : {0, 8, 32, -1}) {
    DpSettings s;
    s.beam = std::max(beam, 8);
    s.beat_multiples = beam >= 0;  // the last run: beam 8 without multiples
    DpSolution reference;
    {
      ThreadLimit one(1);
      reference = SolveDp(dp.problem, s);
    }
    for (int threads : {2, 4}) {
      for (int grain : {1, 7, 64}) {
        ThreadLimit limit(threads);
        s.grain = grain;
        const DpSolution other = SolveDp(dp.problem, s);
        EXPECT_EQ(other.path, reference.path);
        EXPECT_EQ(std::memcmp(&other.cost, &reference.cost, sizeof(double)), 0);
        EXPECT_EQ(other.step_costs, reference.step_costs);
      }
    }
  }
}

TEST(DpSolver, ConsecutiveSourceSegmentsAreFavouredWithoutTheMusicTerm) {
  // Pose-only with D(k -> k+1) = 0: the best path is a run through one track (cost = the
  // initial-pose term plus one jump at most when a track is shorter than the input).
  SyntheticDp dp;
  MakeSyntheticDp(Small(10, 60, 20, 5), 1e-3, &dp);
  const DpSolution solution = SolveDp(dp.problem, Exact(0.0));
  int jumps = 0;
  for (std::size_t i = 1; i < solution.path.size(); ++i) {
    jumps += solution.path[i] != solution.path[i - 1] + 1 ||
             dp.tracks[solution.path[i]] != dp.tracks[solution.path[i - 1]];
  }
  EXPECT_EQ(jumps, 0);
}

TEST(DpSolver, StretchLimitsExcludeCandidates) {
  SyntheticDp dp;
  MakeSyntheticDp(Small(15, 40, 10, 11), 1e-3, &dp);
  // Make half the candidates far too long for the input beats.
  for (int j = 0; j < 40; j += 2) dp.candidate_lengths[j] = 500;
  const DpSolution solution = SolveDp(dp.problem, Exact());
  for (int j : solution.path) EXPECT_NE(j % 2, 0) << "candidate " << j << " is stretched 1/16";
  EXPECT_TRUE(solution.relaxed_steps.empty());
}

TEST(DpSolver, StepsNoCandidateFitsUseTheLeastStretchedOnes) {
  SyntheticDp dp;
  MakeSyntheticDp(Small(6, 20, 10, 13), 1e-3, &dp);
  dp.input_lengths[2] = 400;      // a long break in the music: nothing stretches that far
  dp.candidate_lengths[5] = 190;  // except nearly this one
  const DpSolution solution = SolveDp(dp.problem, Exact());
  ASSERT_EQ(solution.relaxed_steps, std::vector<int>{2});
  EXPECT_EQ(solution.path[2], 5);
}

TEST(DpSolver, InitialPoseTermSteersTheFirstChoice) {
  SyntheticDp dp;
  MakeSyntheticDp(Small(8, 40, 10, 17), 1e-3, &dp);
  for (float& c : dp.initial_costs) c = 100.0f;
  dp.initial_costs[23] = 0.0f;
  EXPECT_EQ(SolveDp(dp.problem, Exact()).path[0], 23);
  EXPECT_EQ(DecodeUnit(SolveDp(dp.problem, DpSettings{}).path[0], 40).candidate, 23);
  dp.problem.initial_costs = nullptr;  // no initial pose: the term vanishes
  const DpSolution free = SolveDp(dp.problem, Exact());
  EXPECT_NEAR(EvaluatePathCost(dp.problem, Exact(), free.path), free.cost, 1e-4 * free.cost);
}

TEST(DpSolver, LambdaTradesPoseCostForMusicMatch) {
  SyntheticDp dp;
  MakeSyntheticDp(Medium(30, 200, 5), 1e-3, &dp);
  const auto music_part = [&](const std::vector<int>& path) {
    return EvaluatePathCost(dp.problem, Exact(1.0), path) -
           EvaluatePathCost(dp.problem, Exact(0.0), path);
  };
  const DpSolution pose_only = SolveDp(dp.problem, Exact(0.0));
  const DpSolution music_heavy = SolveDp(dp.problem, Exact(20.0));
  EXPECT_LT(music_part(music_heavy.path), music_part(pose_only.path));
  EXPECT_GT(EvaluatePathCost(dp.problem, Exact(0.0), music_heavy.path), pose_only.cost);
}

TEST(DpSolver, BadInstancesAndSettingsAreRejected) {
  SyntheticDp dp;
  MakeSyntheticDp(Small(4, 8, 4, 1), 1e-3, &dp);
  DpSettings bad;
  bad.lambda = -1;
  EXPECT_THROW(SolveDp(dp.problem, bad), Error);
  bad = DpSettings{};
  bad.min_stretch = 1.5;
  EXPECT_THROW(SolveDp(dp.problem, bad), Error);
  dp.transitions[3] = NAN;
  EXPECT_THROW(SolveDp(dp.problem, DpSettings{}), Error);
  dp.transitions[3] = 0.0f;
  dp.input_lengths[1] = 0;
  EXPECT_THROW(SolveDp(dp.problem, DpSettings{}), Error);
  dp.input_lengths[1] = 30;
  for (int b = 0; b < dp.problem.bins; ++b) dp.candidate_histograms[b] = 0.0f;
  EXPECT_THROW(SolveDp(dp.problem, DpSettings{}), Error);
  DpProblem empty;
  EXPECT_THROW(SolveDp(empty, DpSettings{}), Error);
}

}  // namespace
}  // namespace choreo::search
