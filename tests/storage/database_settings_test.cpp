#include "storage/database_settings.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "storage/dance_database.h"
#include "storage/file_util.h"
#include "tests/storage/database_test_data.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {

using nlohmann::json;

// The error ParseDatabaseSettings gives for `settings` (kInternal with no message: none).
Error ParseError(const json& settings) {
  try {
    ParseDatabaseSettings(settings, "db/manifest.json");
  } catch (const Error& e) {
    return e;
  }
  return Error(ErrorKind::kInternal, "");
}

TEST(DatabaseSettings, AnEmptyObjectGivesTheDefaultsOfOlderDatabases) {
  const DatabaseSettings s = ParseDatabaseSettings(json::object(), "db/manifest.json");
  EXPECT_EQ(s.settings_version, 1);
  EXPECT_EQ(s.fps, 60.0);
  EXPECT_EQ(s.hop, 512);
  EXPECT_EQ(s.hop, audio::kHopLength);
  EXPECT_EQ(s.sample_rate, 30720.0);
  EXPECT_EQ(s.feature_dim, 34);
  EXPECT_EQ(s.pdf_epsilon, 0.5);
  // Databases from before the setting were analysed with librosa's CQT.
  EXPECT_EQ(s.chroma_cqt, audio::CqtAlgorithm::kLibrosaOctaves);
  EXPECT_EQ(s.codebook.clusters, stats::CodebookSettings{}.clusters);
  EXPECT_EQ(s.default_start_bpm, 120.0);
  EXPECT_TRUE(s.choreo_version.empty());
}

TEST(DatabaseSettings, RoundTripsThroughTheManifestJson) {
  DatabaseSettings s;
  s.choreo_version = "9.8.7";
  s.fps = 30.0;
  s.sample_rate = 15360.0;
  s.codebook.pca_dim = 6;
  s.codebook.clusters = 48;
  s.codebook.seed = 123456789012345ull;
  s.codebook.max_iterations = 7;
  s.codebook.sample_limit = 5000;
  s.pdf_epsilon = 1e-3;
  s.aist_tempo_hints = true;
  s.default_start_bpm = 100.0;
  s.chroma_cqt = audio::CqtAlgorithm::kFullRate;
  s.shard_frames = 1 << 20;
  s.gzip_level = 4;
  s.corpus = {"aist", "corpus", "", "corpus/music", "train"};
  const json j = DatabaseSettingsJson(s);
  EXPECT_EQ(j.at("settings_version"), 1);
  EXPECT_EQ(j.at("chroma_cqt"), "full-rate");
  EXPECT_EQ(j.at("hop"), 512);
  const DatabaseSettings back = ParseDatabaseSettings(json::parse(j.dump()), "m.json");
  EXPECT_EQ(back.choreo_version, s.choreo_version);
  EXPECT_EQ(back.fps, s.fps);
  EXPECT_EQ(back.sample_rate, s.sample_rate);
  EXPECT_EQ(back.codebook.pca_dim, 6);
  EXPECT_EQ(back.codebook.clusters, 48);
  EXPECT_EQ(back.codebook.seed, s.codebook.seed);
  EXPECT_EQ(back.codebook.max_iterations, 7);
  EXPECT_EQ(back.codebook.sample_limit, 5000u);
  EXPECT_EQ(back.pdf_epsilon, 1e-3);
  EXPECT_TRUE(back.aist_tempo_hints);
  EXPECT_EQ(back.default_start_bpm, 100.0);
  EXPECT_EQ(back.chroma_cqt, audio::CqtAlgorithm::kFullRate);
  EXPECT_EQ(back.shard_frames, 1 << 20);
  EXPECT_EQ(back.gzip_level, 4);
  EXPECT_EQ(back.corpus.layout, "aist");
  EXPECT_EQ(back.corpus.music_folder, "corpus/music");
  EXPECT_EQ(back.corpus.split, "train");
  EXPECT_EQ(DatabaseSettingsJson(back), j);
}

TEST(DatabaseSettings, ABadValueNamesTheManifestFileAndTheKey) {
  const struct {
    json settings;
    std::string key;
  } cases[] = {
      {{{"fps", "sixty"}}, "settings.fps"},
      {{{"fps", -60}}, "settings.fps"},
      {{{"pdf_epsilon", 0}}, "settings.pdf_epsilon"},
      {{{"hop", 512.5}}, "settings.hop"},
      {{{"clusters", 1}}, "settings.clusters"},
      {{{"chroma_cqt", "fast"}}, "settings.chroma_cqt"},
      {{{"aist_tempo_hints", "yes"}}, "settings.aist_tempo_hints"},
      {{{"sample_rate", 44100}}, "settings.sample_rate"},
      {{{"corpus", {{"split", 3}}}}, "settings.corpus.split"},
      {json::array(), "settings"},
  };
  for (const auto& c : cases) {
    const Error e = ParseError(c.settings);
    EXPECT_EQ(e.kind(), ErrorKind::kFormat) << c.settings.dump();
    const std::string message = e.what();
    EXPECT_NE(message.find("db/manifest.json: " + c.key), std::string::npos) << message;
  }
}

TEST(DatabaseSettings, RefusesANewerSettingsVersion) {
  const Error e = ParseError({{"settings_version", kDatabaseSettingsVersion + 1}});
  EXPECT_EQ(e.kind(), ErrorKind::kSchemaMismatch);
  EXPECT_NE(std::string(e.what()).find("db/manifest.json"), std::string::npos);
}

TEST(DatabaseSettings, ReadDatabaseIndexParsesThemOnceAndNamesTheManifest) {
  const std::string db = testing::ScratchDir() + "/db";
  testdata::WriteSmallDatabase(db);
  const DatabaseIndex index = ReadDatabaseIndex(db);
  EXPECT_EQ(index.typed_settings.fps, 60.0);
  EXPECT_EQ(index.typed_settings.codebook.clusters, 4);
  EXPECT_EQ(index.settings.at("fps"), 60.0);  // the raw object stays for its readers

  const std::string manifest_path = db + "/manifest.json";
  json manifest = json::parse(ReadFile(manifest_path));
  manifest["settings"]["fps"] = "fast";
  WriteFileAtomically(manifest_path, manifest.dump());
  try {
    ReadDatabaseIndex(db);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kFormat);
    EXPECT_NE(std::string(e.what()).find(manifest_path + ": settings.fps"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace choreo::storage
