// `choreo eval` end to end: motion files and folders it builds itself (AIST++-style pickles, click
// tracks), a choreo database as ground truth, a stitched dance with provenance, the real AIST++
// motions against the reference numbers, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "storage/file_util.h"
#include "storage/hdf5_file.h"
#include "storage/motion_io.h"
#include "storage/smpl_pickle.h"
#include "tests/storage/database_test_data.h"
#include "tests/support/random_motion.h"
#include "tests/support/synthetic_media.h"
#include "tests/support/test_support.h"

namespace choreo {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::RunChoreo;

void WriteDance(const std::string& path, int frames, std::uint64_t seed) {
  storage::WriteMotion(path, testing::RandomMotion(frames, seed));
}

struct Corpus {
  std::string pred, gt, music;
};

// pred/: 3 dances, gt/: 4 dances (an ignored fifth listed in ignore_list.txt), music/: mBR0.wav.
Corpus MakeCorpus(const std::string& dir) {
  Corpus c{dir + "/pred", dir + "/gt", dir + "/music"};
  for (const std::string& d : {c.pred, c.gt, c.music}) fs::create_directories(d);
  for (int i = 0; i < 3; ++i) {
    WriteDance(c.pred + "/gBR_sBM_cAll_d0" + std::to_string(i) + "_mBR0_ch01.pkl", 400, 10 + i);
  }
  for (int i = 0; i < 5; ++i) {
    WriteDance(c.gt + "/gBR_sFM_cAll_d0" + std::to_string(i) + "_mBR0_ch02.pkl", 500 + 50 * i, i);
  }
  std::ofstream(c.gt + "/ignore_list.txt") << "gBR_sFM_cAll_d04_mBR0_ch02\n";
  testing::WriteSyntheticSong(c.music + "/mBR0.wav", 10.0);  // 120 BPM
  return c;
}

json ReadJson(const std::string& path) {
  return json::parse(storage::ReadFile(path));
}

TEST(Eval, PrintsEveryMetricAndWritesTheJson) {
  const std::string dir = testing::ScratchDir();
  const Corpus c = MakeCorpus(dir);
  const auto r = RunChoreo({"eval", "--pred", c.pred, "--gt", c.gt, "--music", c.music, "--json",
                            dir + "/out.json", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  for (const char* word : {"mode published", "FID_k", "FID_g", "Dist_k", "Dist_g", "BeatAlign",
                           "PFC", "ground truth", "predicted", "ignore_list.txt"}) {
    EXPECT_NE(r.out.find(word), std::string::npos) << word << " missing from\n" << r.out;
  }
  const json j = ReadJson(dir + "/out.json");
  for (const char* key : {"fid_k", "fid_g", "dist_k", "dist_g", "dist_k_gt", "dist_g_gt",
                          "beat_align", "beat_align_gt", "pfc", "pfc_gt"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    ASSERT_TRUE(j[key].is_number()) << key << " = " << j[key];
    EXPECT_TRUE(std::isfinite(j[key].get<double>())) << key;
  }
  EXPECT_EQ(j["mode"], "published");
  EXPECT_GT(j["fid_k"].get<double>(), 0.0);
  EXPECT_GT(j["beat_align"].get<double>(), 0.0);
  EXPECT_LE(j["beat_align"].get<double>(), 1.0);
  EXPECT_EQ(j["pred"]["count"], 3);
  EXPECT_EQ(j["gt"]["count"], 4);  // the ignored sequence is left out
  EXPECT_EQ(j["pred"]["beat_align_count"], 3);
  EXPECT_EQ(j["settings"]["crop_frames"], 1200);
  EXPECT_EQ(j["pred"]["motions"][0]["kinetic"].size(), 72u);
  EXPECT_EQ(j["pred"]["motions"][0]["geometric"].size(), 32u);
  EXPECT_NE(j["pred"]["motions"][0]["music"].get<std::string>().find("mBR0.wav"),
            std::string::npos);
  EXPECT_TRUE(j["seams"].is_null());
}

TEST(Eval, CorrectedModeSaysSoAndChangesOnlyFidK) {
  const std::string dir = testing::ScratchDir();
  const Corpus c = MakeCorpus(dir);
  const auto pub =
      RunChoreo({"eval", "--pred", c.pred, "--gt", c.gt, "--json", dir + "/p.json", "-q"});
  const auto fix = RunChoreo({"eval", "--pred", c.pred, "--gt", c.gt, "--mode", "corrected",
                              "--json", dir + "/c.json", "-q"});
  ASSERT_EQ(pub.exit_code, 0) << pub.err;
  ASSERT_EQ(fix.exit_code, 0) << fix.err;
  EXPECT_NE(fix.out.find("mode corrected"), std::string::npos) << fix.out;
  EXPECT_NE(fix.out.find("acceleration fixed"), std::string::npos) << fix.out;
  const json p = ReadJson(dir + "/p.json"), f = ReadJson(dir + "/c.json");
  EXPECT_EQ(f["mode"], "corrected");
  EXPECT_NE(p["fid_k"], f["fid_k"]);
  EXPECT_EQ(p["fid_g"], f["fid_g"]);
  EXPECT_TRUE(p["beat_align"].is_null());  // no --music
}

TEST(Eval, TakesADatabaseAsGroundTruthWithItsStoredBeats) {
  const std::string dir = testing::ScratchDir();
  const Corpus c = MakeCorpus(dir);
  storage::testdata::WriteSmallDatabase(dir + "/db");
  const auto r =
      RunChoreo({"eval", "--pred", c.pred, "--gt", dir + "/db", "--json", dir + "/out.json", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const json j = ReadJson(dir + "/out.json");
  EXPECT_EQ(j["gt"]["count"], 3);
  EXPECT_EQ(j["gt"]["beat_align_count"], 3);  // beats come from the database
  EXPECT_TRUE(j["beat_align_gt"].is_number());
  EXPECT_NE(j["gt"]["motions"][0]["name"].get<std::string>().find("track0"), std::string::npos);
}

TEST(Eval, ScoresTheSeamsOfAStitchedDanceFromItsProvenance) {
  const std::string dir = testing::ScratchDir();
  const Corpus c = MakeCorpus(dir);
  // A stitched dance: two pieces of different dances, joined at frame 200 with a jump.
  motion::Motion a = testing::RandomMotion(400, 1), b = testing::RandomMotion(400, 7);
  for (int t = 200; t < 400; ++t) {
    a.root_positions[std::size_t(t)] = b.root_positions[std::size_t(t)];
    for (int j = 0; j < motion::kJointCount; ++j) a.Rotation(t, j) = b.Rotation(t, j);
  }
  const std::string gen = dir + "/gen";
  fs::create_directories(gen);
  storage::WriteMotion(gen + "/song_dance.pkl", a);
  WriteDance(gen + "/other.pkl", 400, 3);
  // The layout `choreo generate` writes (OUT.<ext>.provenance.json): beat intervals sharing their
  // boundary frames, a fill before the first beat, "transition" where one was blended. The piece
  // at 300 states no "transition" but does not continue its predecessor: it needed one.
  const json provenance = {
      {"format", "choreo-provenance"},
      {"version", 1},
      {"fps", 60},
      {"song", "../music/mBR0.wav"},
      {"segments",
       {{{"start_frame", 20},
         {"end_frame", 100},
         {"track", "x"},
         {"source_first_frame", 20},
         {"source_last_frame", 100},
         {"transition", false}},
        {{"start_frame", 100},
         {"end_frame", 200},
         {"track", "x"},
         {"source_first_frame", 100},
         {"source_last_frame", 200}},
        {{"start_frame", 200},
         {"end_frame", 300},
         {"track", "y"},
         {"source_first_frame", 200},
         {"source_last_frame", 300},
         {"transition", true}},
        {{"start_frame", 300},
         {"end_frame", 399},
         {"track", "z"},
         {"source_first_frame", 0},
         {"source_last_frame", 99}}}},
      {"fills",
       {{{"start_frame", 0}, {"end_frame", 20}, {"track", nullptr}, {"transition", false}}}}};
  std::ofstream(gen + "/song_dance.pkl.provenance.json") << provenance.dump();
  const auto r =
      RunChoreo({"eval", "--pred", gen, "--gt", c.gt, "--json", dir + "/out.json", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("seams: 4 junctions, 50.0% needed a transition"), std::string::npos)
      << r.out;
  const json j = ReadJson(dir + "/out.json");
  ASSERT_TRUE(j["seams"].is_object());
  EXPECT_EQ(j["seams"]["junctions"], 4);
  EXPECT_EQ(j["seams"]["transitions"], 2);
  const json& junctions = j["pred"]["motions"][1]["junctions"];  // sorted: song_dance second
  ASSERT_EQ(junctions.size(), 4u);
  EXPECT_EQ(junctions[2]["frame"], 200);
  EXPECT_EQ(junctions[2]["transition"], true);
  EXPECT_EQ(junctions[3]["transition"], true);
  EXPECT_EQ(junctions[1]["transition"], false);
  // The jump where two different dances meet stands out from the continuous junction.
  EXPECT_GT(junctions[2]["jump"].get<double>(), junctions[1]["jump"].get<double>());
  EXPECT_FALSE(j["pred"]["motions"][0].contains("junctions"));  // no provenance
  // The provenance names the song: BeatAlign for this dance without --music.
  EXPECT_EQ(j["pred"]["beat_align_count"], 1);
}

TEST(Eval, OnRealAistMotionsMatchesTheReferenceNumbers) {
  CHOREO_REQUIRE_SHARED();
  const std::string motions = testing::SharedDir() + "/data/motions/aistpp/";
  const std::string dir = testing::ScratchDir();
  const auto r =
      RunChoreo({"eval", "--pred", motions + "gBR_sBM_cAll_d04_mBR2_ch08.pkl",
                 motions + "gBR_sBM_cAll_d06_mBR2_ch06.pkl",
                 motions + "gJS_sBM_cAll_d03_mJS2_ch07.pkl", "--gt", motions,
                 testing::SharedDir() + "/data/motions/other", "--json", dir + "/out.json", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = ReadJson(dir + "/out.json");
  const storage::H5File refs =
      storage::H5File::OpenReadOnly(testing::SharedDir() + "/refs/motion/motion_refs.h5");
  // Through the pickle reader and FK: float32 pickles, like the reference.
  for (const char* key : {"fid_k", "fid_g"}) {
    const double expected = refs.AttributeDouble("/", key);
    EXPECT_NEAR(j[key].get<double>(), expected, 1e-4 * expected) << key;
  }
  for (const auto& [key, attr] :
       {std::pair{"dist_k", "dist_k_gen"}, std::pair{"dist_g", "dist_g_gen"},
        std::pair{"dist_k_gt", "dist_k_gt"}, std::pair{"dist_g_gt", "dist_g_gt"}}) {
    const double expected = refs.AttributeDouble("/", attr);
    EXPECT_NEAR(j[key].get<double>(), expected, 1e-4 * expected) << key;
  }
}

// Bad input: exit code 1 (2 for usage) and a message naming what is wrong.
void ExpectError(const std::vector<std::string>& args, int code, const std::string& needle) {
  std::vector<std::string> full = {"eval", "-q"};
  full.insert(full.end(), args.begin(), args.end());
  const auto r = RunChoreo(full);
  EXPECT_EQ(r.exit_code, code) << r.err << r.out;
  EXPECT_NE(r.err.find(needle), std::string::npos) << "'" << needle << "' not in:\n" << r.err;
}

TEST(Eval, BadInputGivesClearErrors) {
  const std::string dir = testing::ScratchDir();
  const Corpus c = MakeCorpus(dir);

  // A 23-frame (23, 72) pickle relabelled as (24, 69): 23 joints, the wrong skeleton.
  std::string bytes =
      storage::SerializeSmplPickle(storage::SmplFromMotion(testing::RandomMotion(23, 0)));
  const std::string shape = "K\x17KH", wrong = "K\x18KE";
  const std::size_t at = bytes.find(shape);
  ASSERT_NE(at, std::string::npos) << "the pickle writer changed its shape encoding";
  bytes.replace(at, shape.size(), wrong);
  const std::string skeleton = dir + "/skeleton.pkl";
  storage::WriteFileAtomically(skeleton, bytes);
  ExpectError({"--pred", skeleton, c.pred + "/gBR_sBM_cAll_d00_mBR0_ch01.pkl", "--gt", c.gt}, 1,
              "skeleton.pkl");

  storage::SmplPickle nan = storage::SmplFromMotion(testing::RandomMotion(100, 0));
  nan.poses[1000] = std::nan("");
  storage::WriteSmplPickle(dir + "/nan.pkl", nan);
  ExpectError({"--pred", dir + "/nan.pkl", "--gt", c.gt}, 1, "nan.pkl");
  ExpectError({"--pred", dir + "/nan.pkl", "--gt", c.gt}, 1, "NaN");

  WriteDance(dir + "/short.pkl", 2, 0);
  ExpectError({"--pred", dir + "/short.pkl", "--gt", c.gt}, 1, "short.pkl: 2 frames is too short");

  fs::create_directories(dir + "/empty");
  ExpectError({"--pred", dir + "/empty", "--gt", c.gt}, 1, "empty: no motion files");
  ExpectError({"--pred", c.pred, "--gt", c.gt + "/gBR_sFM_cAll_d00_mBR0_ch02.pkl"}, 1,
              "ground-truth set has 1 motion");
  ExpectError({"--pred", c.pred, "--gt", dir + "/missing"}, 1, "missing: no such file");
  ExpectError({"--pred", c.music + "/mBR0.wav", "--gt", c.gt}, 2, "not a motion file");
  ExpectError({"--pred", c.pred, "--gt", c.gt, "--mode", "buggy"}, 2, "buggy");
  ExpectError({"--pred", c.pred, "--gt", c.gt, "--crop", "-5"}, 2, "--crop");
  ExpectError({"--pred", c.pred, "--gt", c.gt, "--music", dir + "/nowhere"}, 1,
              "nowhere: --music folder not found");
  // An unreadable song is reported, not skipped.
  std::ofstream(c.music + "/mBR0.wav", std::ios::trunc) << "not audio";
  ExpectError({"--pred", c.pred, "--gt", c.gt, "--music", c.music, "--json", dir + "/out.json"}, 1,
              "mBR0.wav");
  // No JSON is left behind by a failed run.
  EXPECT_FALSE(fs::exists(dir + "/out.json"));
}

}  // namespace
}  // namespace choreo
