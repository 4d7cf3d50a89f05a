// bench/quality/quality_suite: which songs a folder gives and what the settings accept. The suite
// itself runs end to end in tests/cli/bench_quality_test.cpp.
#include "bench/quality/quality_suite.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "tests/support/test_support.h"

namespace choreo::bench {
namespace {
namespace fs = std::filesystem;

TEST(QualitySuite, SongsOfAFolderInNameOrderWithoutClickTracks) {
  const std::string dir = testing::ScratchDir();
  for (const char* name : {"b.flac", "a.wav", "click_120bpm.wav", "notes.txt", "c.LICENSE.txt"}) {
    std::ofstream(dir + "/" + name) << "x";
  }
  fs::create_directories(dir + "/sub.wav");  // a folder, not a song
  EXPECT_EQ(SongsIn(dir, "--songs"), (std::vector<std::string>{dir + "/a.wav", dir + "/b.flac"}));
}

TEST(QualitySuite, AMissingOrSonglessFolderIsNamedWithItsOption) {
  const std::string dir = testing::ScratchDir();
  try {
    SongsIn(dir + "/none", "--songs");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNotFound);
    EXPECT_NE(std::string(e.what()).find("--songs"), std::string::npos) << e.what();
  }
  std::ofstream(dir + "/click_090bpm.wav") << "x";
  try {
    SongsIn(dir, "--songs");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput);
    EXPECT_NE(std::string(e.what()).find("no songs"), std::string::npos) << e.what();
  }
}

TEST(QualitySuite, SettingsNeedTwoDancesPerSetAndAWorkFolder) {
  QualitySettings s;
  EXPECT_NO_THROW(s.Validate());
  s.dances_per_set = 1;
  EXPECT_THROW(s.Validate(), Error);
  s.dances_per_set = 50;
  s.workdir.clear();
  EXPECT_THROW(s.Validate(), Error);
}

TEST(QualitySuite, TheDefaultSongsFolderIsTheSharedMusicWhenThere) {
  CHOREO_REQUIRE_SHARED();
  const std::string shared = testing::SharedDir();
  EXPECT_EQ(fs::path(DefaultSongsFolder()), fs::path(shared) / "data" / "music");
}

}  // namespace
}  // namespace choreo::bench
