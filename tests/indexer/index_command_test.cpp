// `choreo index` as a user runs it: exit codes, the summary, h5dump on every shard, and the real
// AIST++ motions of ../shared/data paired with music clips through a manifest.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "storage/dance_database.h"
#include "storage/file_util.h"
#include "tests/indexer/corpus_test_data.h"
#include "tests/support/test_support.h"

namespace choreo::indexer {
namespace {
namespace fs = std::filesystem;

void ExpectEveryShardOpensInH5dump(const std::string& db) {
  int shards = 0;
  for (const auto& e : fs::directory_iterator(db)) {
    if (e.path().extension() != ".h5") continue;
    ++shards;
    const testing::RunResult r = testing::RunShell("h5dump -A '" + e.path().string() + "'");
    EXPECT_EQ(r.exit_code, 0) << e.path() << ": " << r.err;
    EXPECT_NE(r.out.find("choreo-dance-database-shard"), std::string::npos) << e.path();
  }
  EXPECT_GT(shards, 0);
}

TEST(IndexCommand, IndexesACorpusAndSummarises) {
  const std::string dir = testing::ScratchDir();
  testdata::WriteAistCorpus(dir + "/corpus", {2, 2, 4.0});
  storage::WriteFileAtomically(dir + "/corpus/motions/gPO_sBM_cAll_d09_mPO1_ch09.pkl", "junk");
  const testing::RunResult r =
      testing::RunChoreo({"index", dir + "/corpus", "-o", dir + "/db", "--clusters", "6", "--pca",
                          "4", "--shard-frames", "300"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("indexed 4 tracks"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("to 2 music pieces"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("6 clusters (PCA 4), 4 shards"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 problem"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("gPO_sBM_cAll_d09_mPO1_ch09.pkl"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("write shards"), std::string::npos) << "no progress bar: " << r.err;
  ExpectEveryShardOpensInH5dump(dir + "/db");

  // choreo info DB reports the right counts.
  const storage::DatabaseIndex index = storage::ReadDatabaseIndex(dir + "/db");
  const testing::RunResult info = testing::RunChoreo({"info", dir + "/db", "--json"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const nlohmann::json j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["tracks"], 4);
  EXPECT_EQ(j["music"], 2);
  EXPECT_EQ(j["segments"], index.segments.size());
  EXPECT_EQ(j["clusters"], 6);
  EXPECT_EQ(j["pca_dim"], 4);
  EXPECT_EQ(j["frames"], 4 * 240);
  EXPECT_NEAR(j["motion_hours"].get<double>(), 4 * 4.0 / 3600, 1e-9);
  ASSERT_EQ(j["shards"].size(), 4u);
  std::uint64_t bytes = 0;
  for (const auto& s : j["shards"]) {
    EXPECT_EQ(s["bytes"], fs::file_size(dir + "/db/" + s["file"].get<std::string>()));
    bytes += s["bytes"].get<std::uint64_t>();
  }
  EXPECT_EQ(j["bytes"], bytes);
  EXPECT_EQ(j["settings"]["clusters"], 6);
  EXPECT_EQ(j["settings"]["chroma_cqt"], "full-rate");
  const testing::RunResult text = testing::RunChoreo({"info", dir + "/db"});
  EXPECT_NE(text.out.find("tracks        4 ("), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("shard-00003.h5"), std::string::npos) << text.out;
  // A damaged shard: info fails, naming it.
  std::string shard = storage::ReadFile(dir + "/db/shard-00001.h5");
  shard[shard.size() - 9] ^= 1;
  storage::WriteFileAtomically(dir + "/db/shard-00001.h5", shard);
  const testing::RunResult damaged = testing::RunChoreo({"info", dir + "/db"});
  EXPECT_EQ(damaged.exit_code, 1);
  EXPECT_NE(damaged.err.find("shard-00001.h5: checksum mismatch"), std::string::npos)
      << damaged.err;

  // --strict: the same problem is fatal, exit 1, named.
  const testing::RunResult strict = testing::RunChoreo(
      {"index", dir + "/corpus", "-o", dir + "/strict", "--clusters", "6", "--strict"});
  EXPECT_EQ(strict.exit_code, 1);
  EXPECT_NE(strict.err.find("gPO_sBM_cAll_d09_mPO1_ch09.pkl"), std::string::npos) << strict.err;
  EXPECT_FALSE(fs::exists(dir + "/strict/manifest.json"));
}

TEST(IndexCommand, UsageAndInputErrors) {
  const std::string dir = testing::ScratchDir();
  EXPECT_EQ(testing::RunChoreo({"index", dir}).exit_code, 2);  // no -o
  EXPECT_EQ(testing::RunChoreo({"index", dir, "-o", dir + "/db", "--split", "dev"}).exit_code, 2);
  EXPECT_EQ(testing::RunChoreo({"index", dir, "-o", dir + "/db", "--clusters", "1"}).exit_code, 2);
  EXPECT_EQ(testing::RunChoreo({"index", "-o", dir + "/db"}).exit_code, 2);  // no corpus
  fs::create_directories(dir + "/empty/motions");
  fs::create_directories(dir + "/empty/music");
  const testing::RunResult empty = testing::RunChoreo({"index", dir + "/empty", "-o", dir + "/db"});
  EXPECT_EQ(empty.exit_code, 1);
  EXPECT_NE(empty.err.find("no motion files"), std::string::npos) << empty.err;
  storage::WriteFileAtomically(dir + "/bad.csv", "motion,music\nnope.pkl,nope.wav\n");
  const testing::RunResult bad = testing::RunChoreo({"index", dir + "/bad.csv", "-o", dir + "/db"});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("bad.csv:2"), std::string::npos) << bad.err;
  EXPECT_NE(testing::RunChoreo({"index", "--help"}).out.find("--aist-tempo-hints"),
            std::string::npos);
}

TEST(IndexCommand, IndexesTheSharedAistMotionsThroughAManifest) {
  CHOREO_REQUIRE_SHARED();
  const std::string dir = testing::ScratchDir();
  const std::string data = testing::SharedDir() + "/data";
  storage::WriteFileAtomically(
      dir + "/pairs.csv",
      "motion,music,name,genre\n"
      "motions/aistpp/gBR_sBM_cAll_d04_mBR2_ch08.pkl,music/aist_mBR0_clip.wav,,break\n"
      "motions/aistpp/gBR_sBM_cAll_d06_mBR2_ch06.pkl,music/aist_mBR0_clip.wav,,break\n"
      "motions/aistpp/gJS_sBM_cAll_d03_mJS2_ch07.pkl,music/vibe_ace_30s.flac,,jazz\n"
      "motions/aistpp/gJS_sFM_cAll_d02_mJS4_ch09.pkl,music/lets_go_fishin_30s.flac,,jazz\n"
      "motions/other/softcat_sample.pkl,music/click_120bpm_pad.wav,softcat,\n");
  const testing::RunResult r = testing::RunChoreo(
      {"index", data, "--manifest", dir + "/pairs.csv", "-o", dir + "/db", "--aist-tempo-hints"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const storage::DatabaseIndex index = storage::ReadDatabaseIndex(dir + "/db");
  ASSERT_EQ(index.tracks.size(), 5u);
  ASSERT_EQ(index.music.size(), 4u);
  EXPECT_EQ(index.music[0].id, "aist_mBR0_clip");
  EXPECT_EQ(index.music[0].genre, "break");
  EXPECT_EQ(index.music[0].tracks.size(), 2u);  // analysed once for two dances
  EXPECT_EQ(index.tracks[0].name, "gBR_sBM_cAll_d04_mBR2_ch08");
  EXPECT_EQ(index.tracks[3].frame_count,
            std::min(1919, index.music[index.tracks[3].music].frame_count));
  EXPECT_EQ(index.tracks[4].name, "softcat");
  EXPECT_EQ(index.tracks[4].frame_count, 127);
  for (const storage::TrackRecord& t : index.tracks) EXPECT_GT(t.segment_count, 0) << t.name;
  ExpectEveryShardOpensInH5dump(dir + "/db");
}

}  // namespace
}  // namespace choreo::indexer
