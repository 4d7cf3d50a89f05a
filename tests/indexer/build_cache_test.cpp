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

}  // namespace
}  // namespace choreo::indexer
