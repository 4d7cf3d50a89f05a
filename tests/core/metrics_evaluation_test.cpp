// The evaluation protocol (what `choreo eval` runs) on the reference sets of motion_refs.h5 and on
// bad input.
#include "core/metrics/evaluation.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/parallel.h"
#include "tests/core/metrics_refs.h"

namespace choreo::metrics {
namespace {

EvaluationMotion FromReference(const storage::H5File& file, const std::string& stem) {
  EvaluationMotion m;
  m.name = stem;
  m.fps = 60.0;
  m.joints = refs::Joints(file, stem);
  return m;
}

struct ReferenceInputs {
  std::vector<EvaluationMotion> gen, gt;
};

ReferenceInputs Inputs(const storage::H5File& file) {
  ReferenceInputs in;
  for (const std::string& stem : file.AttributeStrings("/", "gen_members")) {
    in.gen.push_back(FromReference(file, stem));
  }
  for (const std::string& stem : file.AttributeStrings("/", "gt_members")) {
    in.gt.push_back(FromReference(file, stem));
  }
  return in;
}

TEST(Evaluation, PublishedModeReproducesTheReferenceNumbers) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File file = refs::Open();
  ReferenceInputs in = Inputs(file);
  // Music for the first generated motion: the reference's 120 BPM grid.
  const std::vector<double> grid = file.AttributeDoubles("/", "beat_align_music_beats");
  in.gen[0].music_beats = std::vector<int>(grid.begin(), grid.end());
  const EvaluationReport r = Evaluate(InMemoryMotions(in.gen), InMemoryMotions(in.gt), {});
  ASSERT_TRUE(r.fid_k && r.fid_g && r.dist_k && r.dist_g);
  EXPECT_TRUE(refs::NearRelative(r.fid_k->fid, file.AttributeDouble("/", "fid_k"), 1e-4));
  EXPECT_TRUE(refs::NearRelative(r.fid_g->fid, file.AttributeDouble("/", "fid_g"), 1e-4));
  EXPECT_TRUE(refs::NearRelative(*r.dist_k, file.AttributeDouble("/", "dist_k_gen"), 1e-4));
  EXPECT_TRUE(refs::NearRelative(*r.dist_g, file.AttributeDouble("/", "dist_g_gen"), 1e-4));
  EXPECT_TRUE(refs::NearRelative(r.dist_k_gt, file.AttributeDouble("/", "dist_k_gt"), 1e-4));
  EXPECT_TRUE(refs::NearRelative(r.dist_g_gt, file.AttributeDouble("/", "dist_g_gt"), 1e-4));
  ASSERT_TRUE(r.pred.beat_align);
  EXPECT_EQ(r.pred.beat_align_count, 1);
  EXPECT_NEAR(*r.pred.beat_align, file.AttributeDouble("/", "beat_align_ref"), 1e-9);
  EXPECT_FALSE(r.gt.beat_align);
  EXPECT_FALSE(r.seams);
  // The ground truth is not cropped (motion 3 has 1919 frames); the notes say who lacks music.
  EXPECT_EQ(r.gt.motions[3].feature_frames, 1919);
  EXPECT_EQ(r.pred.motions[0].feature_frames, 576);
  EXPECT_FALSE(r.notes.empty());
  EXPECT_GT(r.pred.pfc, 0.0);
}

TEST(Evaluation, CorrectedModeChangesOnlyTheAccelerationTerm) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File file = refs::Open();
  const ReferenceInputs in = Inputs(file);
  EvaluationSettings corrected;
  corrected.mode = MetricsMode::kCorrected;
  const EvaluationReport pub = Evaluate(InMemoryMotions(in.gen), InMemoryMotions(in.gt), {});
  const EvaluationReport fix = Evaluate(InMemoryMotions(in.gen), InMemoryMotions(in.gt), corrected);
  const std::vector<double> fixed =
      refs::Dataset(file, in.gen[0].name, "kinetic_features_fixed_zero_start");
  for (int k = 0; k < kKineticFeatureDim; ++k) {
    EXPECT_TRUE(refs::NearRelative(fix.pred.motions[0].kinetic[std::size_t(k)],
                                   fixed[std::size_t(k)], 1e-9));
    if (k % 3 != 2) {
      EXPECT_EQ(fix.pred.motions[0].kinetic[std::size_t(k)],
                pub.pred.motions[0].kinetic[std::size_t(k)]);
    }
  }
  EXPECT_EQ(fix.fid_g->fid, pub.fid_g->fid);
  EXPECT_NE(fix.fid_k->fid, pub.fid_k->fid);
  EXPECT_NE(DescribeMode(MetricsMode::kCorrected).find("fixed"), std::string::npos);
}

TEST(Evaluation, CropsOnlyThePredictedFeatures) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File file = refs::Open();
  const ReferenceInputs in = Inputs(file);
  std::vector<EvaluationMotion> pred = {in.gt[3], in.gt[0]};  // 1919 and 576 frames
  EvaluationSettings crop;
  crop.crop_frames = 300;
  const EvaluationReport r = Evaluate(InMemoryMotions(pred), InMemoryMotions(in.gt), crop);
  EXPECT_EQ(r.pred.motions[0].feature_frames, 300);
  EXPECT_EQ(r.pred.motions[0].frames, 1919);  // BeatAlign and PFC see everything
  EXPECT_EQ(r.gt.motions[3].feature_frames, 1919);
  // The same motion in both sets: cropped differs from whole.
  EXPECT_NE(r.pred.motions[0].kinetic, r.gt.motions[3].kinetic);
}

TEST(Evaluation, IsIdenticalAtAnyThreadCount) {
  CHOREO_REQUIRE_SHARED();
  const storage::H5File file = refs::Open();
  const ReferenceInputs in = Inputs(file);
  const auto run = [&](int threads) {
    ThreadLimit limit(threads);
    return Evaluate(InMemoryMotions(in.gen), InMemoryMotions(in.gt), {});
  };
  const EvaluationReport one = run(1), two = run(2);
  EXPECT_EQ(one.fid_k->fid, two.fid_k->fid);
  EXPECT_EQ(one.fid_g->fid, two.fid_g->fid);
  EXPECT_EQ(one.dist_k_gt, two.dist_k_gt);
  EXPECT_EQ(one.gt.pfc, two.gt.pfc);
}

// Synthetic motions for the error cases, so these never skip.
EvaluationMotion Wiggle(const std::string& name, int frames, double phase) {
  EvaluationMotion m;
  m.name = name;
  m.joints.frames = frames;
  m.joints.xyz.resize(std::size_t(frames) * 72);
  for (int t = 0; t < frames; ++t) {
    for (int k = 0; k < 72; ++k) {
      m.joints.Frame(t)[k] = 0.01 * k + 0.1 * std::sin(0.1 * t + phase + k);
    }
  }
  return m;
}

std::string ErrorOf(const std::vector<EvaluationMotion>& pred,
                    const std::vector<EvaluationMotion>& gt) {
  try {
    Evaluate(InMemoryMotions(pred), InMemoryMotions(gt), {});
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(Evaluation, BadInputGivesClearErrors) {
  const std::vector<EvaluationMotion> gt = {Wiggle("gt0", 100, 0), Wiggle("gt1", 100, 1)};
  const std::vector<EvaluationMotion> pred = {Wiggle("p0", 100, 2), Wiggle("p1", 100, 3)};
  EXPECT_NE(ErrorOf({}, gt).find("predicted set is empty"), std::string::npos);
  EXPECT_NE(ErrorOf(pred, {gt[0]}).find("ground-truth set has 1 motion"), std::string::npos);
  EXPECT_NE(ErrorOf(pred, {}).find("ground-truth set has 0"), std::string::npos);

  std::vector<EvaluationMotion> bad = pred;
  bad[1].joints.xyz[500] = std::nan("");
  const std::string nan = ErrorOf(bad, gt);
  EXPECT_NE(nan.find("p1"), std::string::npos) << nan;
  EXPECT_NE(nan.find("NaN"), std::string::npos) << nan;

  bad = pred;
  bad[0] = Wiggle("short", 3, 0);
  const std::string shortest = ErrorOf(bad, gt);
  EXPECT_NE(shortest.find("short: 3 frames is too short"), std::string::npos) << shortest;

  bad = pred;
  bad[0].fps = 30.0;
  EXPECT_NE(ErrorOf(bad, gt).find("p0: motion is at 30"), std::string::npos);

  bad = pred;
  bad[0].joints.xyz.resize(100 * 23 * 3);  // a 23-joint skeleton
  EXPECT_NE(ErrorOf(bad, gt).find("p0: joint positions hold"), std::string::npos);

  // Several bad motions: the first in order is the one reported, at any thread count.
  bad = pred;
  bad[0].fps = 30.0;
  bad[1].fps = 30.0;
  EXPECT_NE(ErrorOf(bad, gt).find("p0"), std::string::npos);
  EXPECT_THROW(ParseMetricsMode("bugged"), Error);
}

TEST(Evaluation, OnePredictedMotionGivesBeatAlignAndPfcButNoFid) {
  const std::vector<EvaluationMotion> gt = {Wiggle("gt0", 200, 0), Wiggle("gt1", 200, 1)};
  EvaluationMotion one = Wiggle("p0", 200, 2);
  one.music_beats = std::vector<int>{10, 70, 130};
  one.junctions = std::vector<Junction>{{63, true}, {126, false}};
  const EvaluationReport r = Evaluate(InMemoryMotions({one}), InMemoryMotions(gt), {});
  EXPECT_FALSE(r.fid_k);
  EXPECT_FALSE(r.dist_k);
  EXPECT_TRUE(r.pred.beat_align);
  ASSERT_TRUE(r.seams);
  EXPECT_EQ(r.seams->junctions, 2);
  EXPECT_DOUBLE_EQ(r.seams->transition_share, 0.5);
  EXPECT_EQ(r.pred.motions[0].junctions.size(), 2u);
}

}  // namespace
}  // namespace choreo::metrics
