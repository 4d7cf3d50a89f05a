// `choreo bench --quality --quick` end to end on data it builds itself (a small synthetic corpus
// and two synthetic songs): every set and method in the table and the JSON, every figure finite
// and in range, the floor scored better than the shuffled control; and its option errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "storage/file_util.h"
#include "tests/support/synthetic_media.h"
#include "tests/support/test_support.h"

namespace choreo {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using testing::RunChoreo;

const char* const kAlways[] = {"fid_k_corrected",
                               "fid_k_published",
                               "fid_g",
                               "dist_k_corrected",
                               "dist_g",
                               "beat_align",
                               "pfc",
                               "speed_ratio",
                               "hand_p99_speed_ratio",
                               "pelvis_max_distance",
                               "pelvis_median_distance"};
const char* const kShares[] = {"transition_share", "jump_outlier_share", "jerk_outlier_share"};

double Number(const json& set, const char* key) {
  EXPECT_TRUE(set.contains(key) && set[key].is_number()) << set["set"] << " " << key;
  const double value = set.value(key, std::nan(""));
  EXPECT_TRUE(std::isfinite(value)) << set["set"] << " " << key;
  return value;
}

const json& Find(const json& sets, const std::string& name, const std::string& method) {
  for (const json& s : sets) {
    if (s["set"] == name && s["method"] == method) return s;
  }
  ADD_FAILURE() << "no set " << name << " / " << method;
  static const json none = json::object();
  return none;
}

TEST(BenchQuality, QuickSuiteScoresEverySetAndMethodWithSaneFigures) {
  const std::string dir = testing::ScratchDir();
  fs::create_directories(dir + "/songs");
  testing::WriteSyntheticSong(dir + "/songs/slow.wav", 8.0, 0.6);
  testing::WriteSyntheticSong(dir + "/songs/fast.flac", 8.0, 0.4);
  testing::WriteSyntheticSong(dir + "/songs/click_120bpm.wav", 4.0);  // a click track: left out
  const auto r = RunChoreo({"bench", "--quality", "--quick", "-o", dir + "/work", "--songs",
                            dir + "/songs", "--json", dir + "/q.json", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  for (const char* word : {"test-split",
                           "real songs",
                           "held-out",
                           "shuffled",
                           "database",
                           "default",
                           "paper",
                           "(floor)",
                           "(control)",
                           "(matched)",
                           "FID_k, corrected",
                           "FID_k, published",
                           "FID_g",
                           "Dist_k",
                           "Dist_g",
                           "BeatAlign",
                           "PFC",
                           "speed ratio",
                           "hands' p99 speed ratio",
                           "stretch in [0.8, 1.25]",
                           "junctions blended",
                           "seams above p99 jump",
                           "seams above p99 jerk",
                           "pelvis from start, max",
                           "real songs, default, per song"}) {
    EXPECT_NE(r.out.find(word), std::string::npos) << word << "\n" << r.out;
  }

  const json j = json::parse(storage::ReadFile(dir + "/q.json"));
  const json& sets = j["sets"];
  ASSERT_EQ(sets.size(), 7u);
  for (const json& set : sets) {
    EXPECT_GE(set["dances"].get<int>(), 2) << set["set"];
    for (const char* key : kAlways) Number(set, key);
    EXPECT_GT(Number(set, "speed_ratio"), 0.0);
    EXPECT_GE(Number(set, "beat_align"), 0.0);
    EXPECT_LE(Number(set, "beat_align"), 1.0);
  }
  for (const char* name : {"test-split", "real songs"}) {
    for (const char* method : {"default", "paper"}) {
      const json& set = Find(sets, name, method);
      EXPECT_EQ(set["dances"], 12) << name;  // --quick: sets of 12 (6 per song for 2 songs)
      for (const char* key : kShares) {
        EXPECT_GE(Number(set, key), 0.0) << name << " " << key;
        EXPECT_LE(Number(set, key), 1.0) << name << " " << key;
      }
      EXPECT_GE(Number(set, "stretch_in_range_share"), 0.0);
      EXPECT_LE(Number(set, "stretch_in_range_share"), 1.0);
      EXPECT_GT(Number(set, "median_stretch"), 0.4);
      EXPECT_LT(Number(set, "median_stretch"), 2.5);
      EXPECT_GT(set["junctions"].get<int>(), 0);
      // The speed ratio in its two factors: what was chosen, and how fast it was played.
      EXPECT_NEAR(Number(set, "source_speed_ratio") * Number(set, "speed_over_sources"),
                  Number(set, "speed_ratio"), 1e-9);
      EXPECT_GT(Number(set, "speed_over_sources"), 0.5);
      EXPECT_LT(Number(set, "speed_over_sources"), 2.0);
    }
  }
  EXPECT_EQ(Find(sets, "real songs", "default")["songs"], 2);  // the click track left out

  // Song by song, the generated sets add up to their columns: as many dances per song, so the
  // set's BeatAlign and PFC are the means of the songs'; every song names the piece it danced.
  for (const char* name : {"test-split", "real songs"}) {
    const json& set = Find(sets, name, "default");
    const json& songs = set["per_song"];
    ASSERT_EQ(songs.size(), set["songs"].get<std::size_t>()) << name;
    double beat_align = 0.0, pfc = 0.0;
    int dances = 0;
    for (const json& song : songs) {
      EXPECT_FALSE(song["music"].get<std::string>().empty()) << song["song"];
      EXPECT_GT(Number(song, "tempo_bpm"), 40.0) << song["song"];
      EXPECT_LT(Number(song, "tempo_bpm"), 240.0) << song["song"];
      EXPECT_GT(Number(song, "speed_ratio"), 0.0);
      EXPECT_GT(Number(song, "source_speed_ratio"), 0.0);
      EXPECT_GT(Number(song, "hand_p99_speed_ratio"), 0.0);
      EXPECT_GE(Number(song, "half_time_share") + Number(song, "double_time_share"), 0.0);
      EXPECT_LE(Number(song, "half_time_share") + Number(song, "double_time_share"), 1.0);
      beat_align += Number(song, "beat_align") / double(songs.size());
      pfc += Number(song, "pfc") / double(songs.size());
      dances += song["dances"].get<int>();
    }
    EXPECT_EQ(dances, set["dances"].get<int>()) << name;
    EXPECT_NEAR(beat_align, Number(set, "beat_align"), 1e-9) << name;
    EXPECT_NEAR(pfc, Number(set, "pfc"), 1e-9) << name;
  }
  EXPECT_TRUE(Find(sets, "held-out", "(floor)")["per_song"].empty());

  // The floor is the held-out ground truth: it moves like the database, has no seams, and
  // scores far better than its own dances cut into shuffled half-second blocks.
  const json& floor = Find(sets, "held-out", "(floor)");
  const json& control = Find(sets, "shuffled", "(control)");
  EXPECT_TRUE(floor["junctions"].is_null());
  EXPECT_GT(Number(floor, "speed_ratio"), 0.7);
  EXPECT_LT(Number(floor, "speed_ratio"), 1.4);
  EXPECT_LT(Number(floor, "fid_k_corrected"), Number(control, "fid_k_corrected"));
  EXPECT_LT(Number(floor, "fid_k_published"), Number(control, "fid_k_published"));
  EXPECT_GT(Number(control, "jump_outlier_share"), 0.3);
  EXPECT_GT(Number(control, "speed_ratio"), Number(floor, "speed_ratio"));

  // The matched reference: the database's own dances to the pieces the real songs retrieved,
  // as many per song as were generated (when the piece has that many), without seams.
  const json& matched = Find(sets, "real songs", "(matched)");
  EXPECT_EQ(matched["songs"], 2);
  EXPECT_GE(matched["dances"].get<int>(), 2);
  EXPECT_LE(matched["dances"].get<int>(), 12);
  EXPECT_TRUE(matched["junctions"].is_null());
  EXPECT_LT(Number(matched, "fid_k_corrected"), Number(control, "fid_k_corrected"));

  const json& db = j["database"];
  EXPECT_GT(db["dances"].get<int>(), 0);
  for (const char* key : {"mean_joint_speed", "hand_p99_speed", "jump_p99", "jerk_p99"}) {
    EXPECT_GT(db[key].get<double>(), 0.0) << key;
  }

  // --db takes the database just built (its corpus from its manifest): the same figures.
  const auto again = RunChoreo({"bench", "--quality", "--quick", "-o", dir + "/work2", "--db",
                                dir + "/work/quality/db", "--songs", dir + "/songs", "--json",
                                dir + "/q2.json", "-q"});
  ASSERT_EQ(again.exit_code, 0) << again.err << again.out;
  EXPECT_FALSE(fs::exists(dir + "/work2/quality/corpus"));  // nothing synthesised
  json k = json::parse(storage::ReadFile(dir + "/q2.json"));
  ASSERT_EQ(k["sets"].size(), sets.size());
  for (std::size_t i = 0; i < sets.size(); ++i) {
    for (const char* key : {"fid_k_corrected", "fid_g", "beat_align", "speed_ratio"}) {
      EXPECT_EQ(k["sets"][i][key], sets[i][key]) << sets[i]["set"] << " " << key;
    }
  }
}

TEST(BenchQuality, ItsOptionsNeedQualityAndBadFoldersAreNamed) {
  const std::string dir = testing::ScratchDir();
  auto r = RunChoreo({"bench", "--songs", dir, "-o", dir + "/work", "-q"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--quality"), std::string::npos) << r.err;
  r = RunChoreo(
      {"bench", "--quality", "--quick", "--songs", dir + "/none", "-o", dir + "/w", "-q"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("--songs"), std::string::npos) << r.err;
  fs::create_directories(dir + "/clicks");
  testing::WriteSyntheticSong(dir + "/clicks/click_090bpm.wav", 2.0);
  r = RunChoreo(
      {"bench", "--quality", "--quick", "--songs", dir + "/clicks", "-o", dir + "/w", "-q"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("no songs"), std::string::npos) << r.err;
  fs::create_directories(dir + "/one");
  testing::WriteSyntheticSong(dir + "/one/song.wav", 2.0);
  r = RunChoreo({"bench", "--quality", "--db", dir + "/no-db", "--songs", dir + "/one", "-q"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("no-db"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace choreo
