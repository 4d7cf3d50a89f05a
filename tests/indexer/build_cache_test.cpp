#include "indexer/build_cache.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "storage/checksum.h"
#include "storage/file_util.h"
#include "tests/support/test_support.h"

namespace choreo::indexer {
namespace {
namespace fs = std::filesystem;

int CountFiles(const std::string& dir) {
  int n = 0;
  if (!fs::exists(dir)) return 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

TEST(BuildCache, ChecksumFollowsTheFileContent) {
  const std::string dir = testing::ScratchDir();
  const BuildCache cache(dir + "/cache", true);
  storage::WriteFileAtomically(dir + "/a.bin", "first content");
  const std::string first = cache.FileChecksum(dir + "/a.bin");
  EXPECT_EQ(first, storage::BytesChecksum("first content"));
  EXPECT_EQ(CountFiles(dir + "/cache"), 1);
  EXPECT_EQ(cache.FileChecksum(dir + "/a.bin"), first);  // from the cache
  storage::WriteFileAtomically(dir + "/a.bin", "second, longer content");
  EXPECT_EQ(cache.FileChecksum(dir + "/a.bin"), storage::BytesChecksum("second, longer content"));
  // A damaged entry is recomputed, not trusted.
  for (const auto& e : fs::recursive_directory_iterator(dir + "/cache")) {
    if (e.is_regular_file()) storage::WriteFileAtomically(e.path().string(), "{broken");
  }
  EXPECT_EQ(cache.FileChecksum(dir + "/a.bin"), storage::BytesChecksum("second, longer content"));
}

TEST(BuildCache, StoresMusicAndMotionAndCanBeOff) {
  const std::string dir = testing::ScratchDir();
  const BuildCache cache(dir + "/cache", true);
  audio::MusicFeatures f;
  f.fps = 60;
  f.duration_seconds = 0.05;
  f.tempo_bpm = 123.5;
  f.frame_count = 3;
  for (int i = 0; i < 3 * audio::kMusicFeatureDim; ++i) f.frames.push_back(0.25f * i);
  f.beat_frames = {0, 2};
  EXPECT_FALSE(cache.LoadMusic("k").has_value());
  cache.StoreMusic("k", f);
  const auto back = cache.LoadMusic("k");
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->frames, f.frames);
  EXPECT_EQ(back->beat_frames, f.beat_frames);
  EXPECT_EQ(back->frame_count, 3);
  EXPECT_EQ(back->tempo_bpm, 123.5);
  EXPECT_FALSE(cache.LoadMusic("other key").has_value());
  cache.StoreMotion("m", {240, 60.0});
  ASSERT_TRUE(cache.LoadMotion("m").has_value());
  EXPECT_EQ(cache.LoadMotion("m")->frames, 240);

  const BuildCache off(dir + "/off", false);
  storage::WriteFileAtomically(dir + "/a.bin", "x");
  EXPECT_EQ(off.FileChecksum(dir + "/a.bin"), storage::BytesChecksum("x"));
  off.StoreMusic("k", f);
  off.StoreMotion("m", {1, 60.0});
  EXPECT_FALSE(off.LoadMusic("k").has_value());
  EXPECT_EQ(CountFiles(dir + "/off"), 0);
}

std::vector<std::string> EntriesIn(const std::string& dir) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files.push_back(e.path().string());
  }
  return files;
}

// Issue 17: every entry carries a checksum; a damaged one (one byte changed, still well-formed)
// is recomputed, never trusted.
TEST(BuildCache, ADamagedEntryIsNotTrusted) {
  const std::string dir = testing::ScratchDir();
  const BuildCache cache(dir + "/cache", true);
  audio::MusicFeatures f;
  f.fps = 60;
  f.tempo_bpm = 120;
  f.frame_count = 50;
  for (int i = 0; i < 50 * audio::kMusicFeatureDim; ++i) f.frames.push_back(1.0f + 0.5f * i);
  f.beat_frames = {0, 30};
  cache.StoreMusic("music", f);
  ASSERT_TRUE(cache.LoadMusic("music").has_value());
  // Change one frame value in the file (found by its bytes: the float 1.0 + 0.5 * 1000).
  const std::string music = EntriesIn(dir + "/cache/music").at(0);
  std::string bytes = storage::ReadFile(music);
  const float value = 1.0f + 0.5f * 1000;
  const std::size_t at = bytes.find(std::string(reinterpret_cast<const char*>(&value), 4));
  ASSERT_NE(at, std::string::npos);
  bytes[at + 3] ^= 0x01;
  storage::WriteFileAtomically(music, bytes);
  EXPECT_FALSE(cache.LoadMusic("music").has_value());

  cache.StoreMotion("motion", {240, 60.0});
  const std::string motion = EntriesIn(dir + "/cache/motion").at(0);
  std::string text = storage::ReadFile(motion);
  const std::size_t frames = text.find("240");
  ASSERT_NE(frames, std::string::npos);
  text[frames] = '9';  // still valid JSON, and the same key
  storage::WriteFileAtomically(motion, text);
  EXPECT_FALSE(cache.LoadMotion("motion").has_value());
}

// Issue 17: a cache that cannot be written is not an error: nothing is stored, nothing thrown.
TEST(BuildCache, AnUnwritableCacheIsNotAnError) {
  const std::string dir = testing::ScratchDir();
  storage::WriteFileAtomically(dir + "/cache", "a file where the folder should be");
  const BuildCache cache(dir + "/cache", true);
  storage::WriteFileAtomically(dir + "/a.bin", "content");
  EXPECT_EQ(cache.FileChecksum(dir + "/a.bin"), storage::BytesChecksum("content"));
  audio::MusicFeatures f;
  f.fps = 60;
  f.frame_count = 1;
  f.frames.assign(audio::kMusicFeatureDim, 0.5f);
  EXPECT_NO_THROW(cache.StoreMusic("k", f));
  EXPECT_NO_THROW(cache.StoreMotion("m", {1, 60.0}));
  EXPECT_FALSE(cache.LoadMusic("k").has_value());
  EXPECT_EQ(storage::ReadFile(dir + "/cache"), "a file where the folder should be");
}

}  // namespace
}  // namespace choreo::indexer
