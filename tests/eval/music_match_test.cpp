// eval/music_match: which song a motion's BeatAlign uses, and the beats of songs.
#include "eval/music_match.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/progress.h"
#include "storage/dance_database.h"
#include "tests/eval/eval_test_util.h"
#include "tests/support/synthetic_media.h"
#include "tests/support/test_support.h"

namespace choreo::eval {
namespace {
using testutil::ExpectError;

TEST(MusicMatch, ProvenanceSongFirstThenTheMusicIdThenTheStem) {
  const std::string dir = testing::ScratchDir();
  for (const char* name : {"mBR0.wav", "gBR_sBM_cAll_d04_mPO1_ch01.flac", "other.wav"}) {
    std::ofstream(dir + "/" + name) << "x";
  }
  MotionEntry e;
  e.sequence = "gBR_sBM_cAll_d04_mBR0_ch01";
  EXPECT_EQ(MatchMusic(e, nullptr, dir), dir + "/mBR0.wav");
  EXPECT_EQ(MatchMusic(e, nullptr, ""), "");
  e.sequence = "gBR_sBM_cAll_d04_mPO1_ch01";  // no mPO1.*: the stem
  EXPECT_EQ(MatchMusic(e, nullptr, dir), dir + "/gBR_sBM_cAll_d04_mPO1_ch01.flac");
  e.sequence = "unmatched";
  EXPECT_EQ(MatchMusic(e, nullptr, dir), "");
  DanceProvenance p;
  p.song = dir + "/other.wav";
  EXPECT_EQ(MatchMusic(e, &p, dir), dir + "/other.wav");
  p.song = dir + "/gone.wav";
  e.provenance = dir + "/dance.provenance.json";
  ExpectError([&] { MatchMusic(e, &p, dir); }, ErrorKind::kNotFound, "gone.wav");
  e.database = std::make_shared<const storage::DatabaseIndex>();  // stored beats
  EXPECT_EQ(MatchMusic(e, nullptr, dir), "");
}

TEST(MusicMatch, BeatsOfEachSongOnceAtItsTempo) {
  const std::string dir = testing::ScratchDir();
  testing::WriteSyntheticSong(dir + "/a.wav", 8.0, 0.5);  // 120 BPM: 30 frames
  testing::WriteSyntheticSong(dir + "/b.wav", 8.0, 0.4);  // 150 BPM: 24 frames
  NullProgress progress;
  const auto beats = BeatsOfSongs({dir + "/b.wav", dir + "/a.wav", dir + "/b.wav"}, progress);
  ASSERT_EQ(beats.size(), 2u);
  const double expected[] = {30.0, 24.0};
  int i = 0;
  for (const auto& [song, frames] : beats) {
    ASSERT_GE(frames.size(), 8u) << song;
    const double period = double(frames.back() - frames.front()) / double(frames.size() - 1);
    EXPECT_NEAR(period, expected[i++], 1.0) << song;
  }
  EXPECT_TRUE(BeatsOfSongs({}, progress).empty());
  ExpectError([&] { BeatsOfSongs({dir + "/none.wav"}, progress); }, ErrorKind::kNotFound,
              "none.wav");
}

}  // namespace
}  // namespace choreo::eval
