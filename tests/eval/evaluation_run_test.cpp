// eval/evaluation_run: a whole `choreo eval` run as a call, and its JSON.
#include "eval/evaluation_run.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "storage/motion_io.h"
#include "tests/eval/eval_test_util.h"
#include "tests/support/random_motion.h"
#include "tests/support/synthetic_media.h"
#include "tests/support/test_support.h"

namespace choreo::eval {
namespace {
namespace fs = std::filesystem;
using testutil::ExpectError;

struct Folders {
  std::string pred, gt, music;
};

Folders MakeFolders(const std::string& dir) {
  Folders f{dir + "/pred", dir + "/gt", dir + "/music"};
  for (const std::string& d : {f.pred, f.gt, f.music}) fs::create_directories(d);
  for (int i = 0; i < 3; ++i) {
    storage::WriteMotion(f.pred + "/gBR_sBM_cAll_d0" + std::to_string(i) + "_mBR0_ch01.pkl",
                         testing::RandomMotion(300, 10 + i));
    storage::WriteMotion(f.gt + "/gBR_sFM_cAll_d0" + std::to_string(i) + "_mBR0_ch02.pkl",
                         testing::RandomMotion(350, 20 + i));
  }
  testing::WriteSyntheticSong(f.music + "/mBR0.wav", 6.0);
  return f;
}

TEST(EvaluationRun, ScoresBothSetsWithTheirMusicAndWritesEveryNumber) {
  const Folders f = MakeFolders(testing::ScratchDir());
  EvaluationRequest request;
  request.pred = {f.pred};
  request.gt = {f.gt};
  request.music_dir = f.music;
  request.settings.crop_frames = 0;
  NullProgress progress;
  const EvaluationRun run = RunEvaluation(request, progress);
  ASSERT_TRUE(run.report.fid_k && run.report.fid_g);
  EXPECT_GT(run.report.fid_k->fid, 0.0);
  EXPECT_EQ(run.report.pred.beat_align_count, 3);
  EXPECT_EQ(run.report.gt.beat_align_count, 3);
  EXPECT_EQ(run.pred->entry(0).music, f.music + "/mBR0.wav");

  const nlohmann::json j = ReportJson(run, request);
  EXPECT_DOUBLE_EQ(j["fid_k"].get<double>(), run.report.fid_k->fid);
  EXPECT_EQ(j["settings"]["music_dir"], f.music);
  EXPECT_EQ(j["settings"]["crop_frames"], 0);
  EXPECT_EQ(j["pred"]["motions"].size(), 3u);
  EXPECT_EQ(j["gt"]["motions"][0]["music"], f.music + "/mBR0.wav");
  EXPECT_TRUE(j["seams"].is_null());  // no provenance
}

TEST(EvaluationRun, WithoutMusicItSaysHowToGetBeatAlign) {
  const Folders f = MakeFolders(testing::ScratchDir());
  EvaluationRequest request;
  request.pred = {f.pred};
  request.gt = {f.gt};
  NullProgress progress;
  const EvaluationRun run = RunEvaluation(request, progress);
  EXPECT_FALSE(run.report.pred.beat_align);
  ASSERT_FALSE(run.report.notes.empty());
  EXPECT_NE(run.report.notes.back().find("--music"), std::string::npos);
  EXPECT_TRUE(ReportJson(run, request)["beat_align"].is_null());
}

TEST(EvaluationRun, BadSettingsAndFoldersAreNamed) {
  const Folders f = MakeFolders(testing::ScratchDir());
  EvaluationRequest request;
  request.pred = {f.pred};
  request.gt = {f.gt};
  request.music_dir = f.music + "-missing";
  NullProgress progress;
  ExpectError([&] { RunEvaluation(request, progress); }, ErrorKind::kNotFound, "--music");
  request.music_dir.clear();
  request.settings.crop_frames = -1;
  ExpectError([&] { ValidateRequest(request); }, ErrorKind::kUsage, "crop");
  PreparedSet set = PrepareSet({FileEntry(f.pred + "/gBR_sBM_cAll_d00_mBR0_ch01.pkl")}, f.music);
  EXPECT_EQ(set.entries[0].music, f.music + "/mBR0.wav");
  EXPECT_EQ(set.provenance.size(), 1u);
}

}  // namespace
}  // namespace choreo::eval
