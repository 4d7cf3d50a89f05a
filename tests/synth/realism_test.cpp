// synth/realism: the style-matched side draws synthetic dances of the real folder's
// genre x situation mix, in the real folder's shares of frames.
#include "synth/realism.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "storage/motion_io.h"
#include "synth/dance_synthesizer.h"
#include "tests/support/test_support.h"

namespace choreo::synth {
namespace {

namespace fs = std::filesystem;

// A dance standing in for a real sequence: `seconds` of gBR (style 0) or gJS (style 8).
void WriteStandIn(const fs::path& path, int style, double seconds) {
  synth::DanceSpec spec;
  spec.style = style;
  spec.seconds = seconds;
  for (double t = 0.4; t < seconds + 1.0; t += 0.5) spec.beat_times.push_back(t);
  storage::WriteMotion(path.string(), synth::SynthesizeDance(spec).motion);
}

TEST(SyntheticRealism, StyleMatchedSideHasTheRealFoldersGenreSituationMixAndShares) {
  const fs::path dir = fs::path(testing::ScratchDir()) / "realism-matched";
  fs::remove_all(dir);
  fs::create_directories(dir);
  WriteStandIn(dir / "gBR_sBM_cAll_d04_mBR2_ch08.pkl", 0, 6.0);
  WriteStandIn(dir / "gJS_sFM_cAll_d02_mJS4_ch09.pkl", 8, 2.0);
  WriteStandIn(dir / "gJS_sBM_cAll_d03_mJS2_ch07.pkl", 8, 2.0);
  WriteStandIn(dir / "not_an_aist_name.pkl", 8, 2.0);
  RealismSettings settings;
  settings.real_folder = dir.string();
  settings.plan = {20, 23, 2.0, 3};  // 2 songs per genre, 12 sBM and 11 sFM dances each
  const RealismReport report = MeasureRealism(settings);

  EXPECT_EQ(report.unnamed_real, 1);
  EXPECT_EQ(report.real.statistics.clips, 4) << "the pooled real side keeps every file";
  EXPECT_EQ(report.matched_real.statistics.clips, 3);
  ASSERT_EQ(report.groups.size(), 4u);  // three genre x situation groups, then gJS
  EXPECT_EQ(report.groups[0].label, "gBR_sBM");
  EXPECT_EQ(report.groups[1].label, "gJS_sBM");
  EXPECT_EQ(report.groups[2].label, "gJS_sFM");
  EXPECT_EQ(report.groups[3].label, "gJS");
  EXPECT_NEAR(report.groups[0].real_share, 0.6, 1e-9);
  EXPECT_NEAR(report.groups[3].real_share, 0.4, 1e-9);
  // 20 dances of equal length in the shares 0.6 / 0.2 / 0.2: 12, 4 and 4 of them.
  EXPECT_EQ(report.groups[0].synthetic_clips, 12);
  EXPECT_EQ(report.groups[1].synthetic_clips, 4);
  EXPECT_EQ(report.groups[2].synthetic_clips, 4);
  EXPECT_EQ(report.groups[3].synthetic_clips, 8);
  EXPECT_EQ(report.matched_synthetic.statistics.clips, 20);
  for (const RealismGroup& g : report.groups)
    EXPECT_NEAR(g.synthetic_share, g.real_share, 1e-9) << g.label;
  EXPECT_EQ(report.synthetic.statistics.clips, 20) << "the pooled side: one dance per song";
  fs::remove_all(dir);
}

// A side whose every speed, travel and height deviation is `scale` times the real side's.
RealismSide Scaled(const RealismSide& real, double scale) {
  RealismSide s = real;
  for (metrics::SpeedDistribution& d : s.statistics.speed) {
    d.mean *= scale, d.p50 *= scale, d.p99 *= scale;
  }
  s.statistics.floor_travel *= scale;
  s.statistics.pelvis_height_std *= scale;
  return s;
}

TEST(SyntheticRealism, TargetsAreJudgedWithTheirOwnTolerances) {
  RealismSide real;
  for (metrics::SpeedDistribution& d : real.statistics.speed) d = {1.0, 0.5, 4.0};
  real.statistics.floor_travel = 0.4, real.statistics.pelvis_height_std = 0.06, real.pfc = 2.0;

  const RealismTargets same = JudgeRealism(real, real);
  EXPECT_EQ(same.speeds, 18);
  EXPECT_EQ(same.speeds_met, 18);
  EXPECT_TRUE(same.travel && same.height && same.pfc);

  // 0.72 of the real: outside +-25% (mean, p50) but inside +-30% (p99, travel, height).
  const RealismTargets slow = JudgeRealism(Scaled(real, 0.72), real);
  EXPECT_EQ(slow.speeds_met, 6) << "only the six p99s";
  EXPECT_TRUE(slow.travel && slow.height);
  const RealismTargets slower = JudgeRealism(Scaled(real, 0.69), real);
  EXPECT_EQ(slower.speeds_met, 0);
  EXPECT_FALSE(slower.travel || slower.height);

  RealismSide sliding = real;
  sliding.pfc = 2.5;
  EXPECT_FALSE(JudgeRealism(sliding, real).pfc);
}

}  // namespace
}  // namespace choreo::synth
