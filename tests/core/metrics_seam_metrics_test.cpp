// Seam metrics on dances with a known discontinuity.
#include "core/metrics/seam_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace choreo::metrics {
namespace {

using motion::JointPositions;

// Every joint swings on its own smooth curve (0.1 m amplitude); from `cut` on, the whole body
// is displaced by `offset` metres along x.
JointPositions Swing(int frames, double phase, int cut = -1, double offset = 0.0) {
  JointPositions joints;
  joints.frames = frames;
  joints.xyz.resize(std::size_t(frames) * 72);
  for (int t = 0; t < frames; ++t) {
    for (int j = 0; j < 24; ++j) {
      double* p = joints.Frame(t) + 3 * j;
      const double s = 0.1 * std::sin(0.2 * t + phase + 0.3 * j);
      p[0] = s + 0.05 * j + (cut >= 0 && t >= cut ? offset : 0.0);
      p[1] = 1.0 + 0.5 * s;
      p[2] = 0.1 * std::cos(0.15 * t + j);
    }
  }
  return joints;
}

SeamReference ReferenceOf(const std::vector<JointPositions>& sources) {
  SeamReference reference;
  for (const JointPositions& s : sources) reference.Add(MeasureSteps(s, 60.0));
  reference.Finish();
  return reference;
}

TEST(SeamMetrics, MeasuresAJumpAndItsJerkAgainstTheSources) {
  const SeamReference reference = ReferenceOf({Swing(200, 0.0), Swing(200, 1.0)});
  EXPECT_EQ(reference.steps(), 2u * 199u);
  const JointPositions dance = Swing(120, 0.5, 60, 0.2);
  const StepMeasures steps = MeasureSteps(dance, 60.0);
  // The step into frame 60 moves every joint by ~0.2 m more than its own smooth motion.
  EXPECT_GT(steps.jump[59], 0.19);
  EXPECT_LT(steps.jump[59], 0.25);
  const std::vector<JunctionScore> scores =
      ScoreJunctions(steps, {{60, true}, {30, false}}, reference, "dance");
  ASSERT_EQ(scores.size(), 2u);
  EXPECT_EQ(scores[0].jump_rank, 1.0);  // above every source step
  EXPECT_EQ(scores[0].jerk_rank, 1.0);
  // A junction in the smooth part looks like an ordinary step.
  EXPECT_LT(scores[1].jump_rank, 1.0);
  EXPECT_LT(scores[1].jerk, reference.JerkPercentile(100.0));
  // The jerk of a step of height h: the stencils around it see h, -2h and h; the largest,
  // 2h = 0.4 m, times 60^3 (plus the smooth motion's own small share).
  EXPECT_NEAR(scores[0].jerk, 0.4 * 216000.0, 0.02 * 0.4 * 216000.0);

  const SeamSummary summary = SummarizeSeams(scores, reference);
  EXPECT_EQ(summary.junctions, 2);
  EXPECT_EQ(summary.transitions, 1);
  EXPECT_DOUBLE_EQ(summary.transition_share, 0.5);
  EXPECT_DOUBLE_EQ(summary.jump_outlier_share, 0.5);
  EXPECT_DOUBLE_EQ(summary.jump_max, scores[0].jump);
  EXPECT_DOUBLE_EQ(summary.jump_median, 0.5 * (scores[0].jump + scores[1].jump));
  EXPECT_DOUBLE_EQ(summary.reference_jump_outlier, reference.JumpPercentile(99.0));
}

TEST(SeamMetrics, PercentilesInterpolateLikeNumpy) {
  SeamReference reference;
  reference.Add({{5, 1, 4, 2, 3}, {10, 20, 30, 40, 50}});
  reference.Finish();
  EXPECT_DOUBLE_EQ(reference.JumpPercentile(99.0), 4.96);
  EXPECT_DOUBLE_EQ(reference.JumpPercentile(50.0), 3.0);
  EXPECT_DOUBLE_EQ(reference.JerkPercentile(25.0), 20.0);
  EXPECT_DOUBLE_EQ(reference.JumpRank(3.0), 0.6);
  EXPECT_DOUBLE_EQ(reference.JumpRank(0.5), 0.0);
}

TEST(SeamMetrics, RejectsJunctionsOutsideTheDanceAndTooShortClips) {
  const SeamReference reference = ReferenceOf({Swing(50, 0.0)});
  const StepMeasures steps = MeasureSteps(Swing(50, 0.3), 60.0);
  try {
    ScoreJunctions(steps, {{50, false}}, reference, "gen.bvh");
    FAIL() << "junction past the end accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gen.bvh"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ScoreJunctions(steps, {{0, false}}, reference, "x"), Error);
  EXPECT_THROW(MeasureSteps(Swing(3, 0.0), 60.0), Error);
  EXPECT_THROW(SeamReference().JumpPercentile(50.0), Error);
  const SeamSummary none = SummarizeSeams({}, reference);
  EXPECT_EQ(none.junctions, 0);
  EXPECT_EQ(none.transition_share, 0.0);
}

}  // namespace
}  // namespace choreo::metrics
