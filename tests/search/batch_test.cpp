// search/batch: finding songs, planning outputs, and running a batch in which one song fails,
// at two thread counts, then again with finished songs skipped.
#include "search/batch.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "storage/file_util.h"
#include "tests/search/test_database.h"
#include "tests/support/test_support.h"

namespace choreo::search {
namespace {
namespace fs = std::filesystem;
using testdata::SharedDatabase;
using testdata::SharedGenerator;

void Touch(const std::string& path, const std::string& bytes = "") {
  std::ofstream(path, std::ios::binary) << bytes;
}

TEST(Batch, FindsTheAudioFilesOfFoldersByNameAndKeepsFilesAsGiven) {
  const std::string dir = testing::ScratchDir();
  fs::create_directories(dir + "/songs/inner");
  for (const char* name : {"b.flac", "a.wav", "notes.txt", "inner/c.wav"}) {
    Touch(dir + "/songs/" + name);
  }
  Touch(dir + "/single.mp3");
  const std::vector<std::string> found = FindSongs({dir + "/songs", dir + "/single.mp3"});
  EXPECT_EQ(found, (std::vector<std::string>{dir + "/songs/a.wav", dir + "/songs/b.flac",
                                             dir + "/single.mp3"}));
  try {
    FindSongs({dir + "/missing.wav"});
    FAIL() << "a missing song was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNotFound);
    EXPECT_NE(std::string(e.what()).find("missing.wav"), std::string::npos) << e.what();
  }
}

TEST(Batch, SongsWithTheSameStemGetNumberedOutputs) {
  const std::vector<BatchJob> jobs =
      PlanBatch({"/x/song.wav", "/y/song.flac", "/z/other.wav", "/w/song.ogg"}, "out", "pkl");
  ASSERT_EQ(jobs.size(), 4u);
  EXPECT_EQ(jobs[0].output, "out/song.pkl");
  EXPECT_EQ(jobs[1].output, "out/song-2.pkl");
  EXPECT_EQ(jobs[2].output, "out/other.pkl");
  EXPECT_EQ(jobs[3].output, "out/song-3.pkl");
  EXPECT_EQ(jobs[1].song, "/y/song.flac");
}

TEST(Batch, AFailingSongIsReportedTheRestAreTheSameAtAnyThreadCountAndRerunsSkipThem) {
  const Generator& generator = SharedGenerator();
  const std::string dir = testing::ScratchDir();
  const std::string broken = dir + "/broken.wav";
  Touch(broken, "RIFF this is not a wave file");
  const std::vector<std::string> songs = {SharedDatabase().held_out[0], broken,
                                          SharedDatabase().held_out[1]};
  BatchSettings settings;
  NullProgress progress;
  const auto run = [&](int threads, const std::string& folder) {
    ThreadLimit limit(threads);
    return RunBatch(generator, PlanBatch(songs, dir + "/" + folder, "pkl"), settings, progress);
  };
  const BatchSummary one = run(1, "one");
  ASSERT_EQ(one.songs.size(), 3u);
  EXPECT_EQ(one.generated, 2);
  EXPECT_EQ(one.failed, 1);
  EXPECT_EQ(one.songs[1].status, SongOutcome::Status::kFailed);
  EXPECT_NE(one.songs[1].error.find("broken.wav"), std::string::npos) << one.songs[1].error;
  EXPECT_FALSE(fs::exists(one.songs[1].output)) << "a failed song left an output";
  EXPECT_GT(one.songs[0].frames, 0);
  EXPECT_GT(one.songs[2].beat_intervals, 0);

  const BatchSummary two = run(2, "two");
  EXPECT_EQ(two.generated, 2);
  for (int i : {0, 2}) {
    EXPECT_EQ(storage::ReadFile(two.songs[i].output), storage::ReadFile(one.songs[i].output))
        << songs[i];
  }

  const BatchSummary again = run(2, "two");  // the same folder: finished songs are skipped
  EXPECT_EQ(again.skipped, 2);
  EXPECT_EQ(again.generated, 0);
  EXPECT_EQ(again.failed, 1);  // the broken song is tried again, and fails again
  EXPECT_EQ(again.songs[0].status, SongOutcome::Status::kSkipped);

  settings.generate.seed = 5;  // other settings: nothing counts as finished
  const BatchSummary other = run(2, "two");
  EXPECT_EQ(other.generated, 2);
  EXPECT_EQ(other.skipped, 0);
}

}  // namespace
}  // namespace choreo::search
