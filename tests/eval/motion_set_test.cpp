// eval/motion_set: which motions a PATH names, in which order, with which provenance.
#include "eval/motion_set.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "storage/motion_io.h"
#include "tests/eval/eval_test_util.h"
#include "tests/storage/database_test_data.h"
#include "tests/support/random_motion.h"
#include "tests/support/test_support.h"

namespace choreo::eval {
namespace {
namespace fs = std::filesystem;
using testutil::ExpectError;

void WriteDance(const std::string& path, std::uint64_t seed) {
  storage::WriteMotion(path, testing::RandomMotion(20, seed));
}

TEST(MotionSet, FindsTheProvenanceBesideAMotionInItsOrderOfNames) {
  const std::string dir = testing::ScratchDir();
  WriteDance(dir + "/a.pkl", 1);
  EXPECT_EQ(FindProvenance(dir + "/a.pkl"), "");
  std::ofstream(dir + "/a.provenance.json") << "{}";  // another format's name: not a.pkl's
  EXPECT_EQ(FindProvenance(dir + "/a.pkl"), "");
  std::ofstream(dir + "/a.pkl.provenance.json") << "{}";
  EXPECT_EQ(FindProvenance(dir + "/a.pkl"), dir + "/a.pkl.provenance.json");
  std::ofstream(dir + "/a.pkl.json") << "{}";
  EXPECT_EQ(FindProvenance(dir + "/a.pkl"), dir + "/a.pkl.json");
  std::ofstream(dir + "/a.json") << "{}";
  EXPECT_EQ(FindProvenance(dir + "/a.pkl"), dir + "/a.json");
  EXPECT_EQ(FileEntry(dir + "/a.pkl").provenance, dir + "/a.json");
  EXPECT_EQ(FileEntry(dir + "/a.pkl").sequence, "a");
}

TEST(MotionSet, ReadsTheIgnoreListOfAFolderOrOfTheCorpusAboveMotions) {
  const std::string dir = testing::ScratchDir();
  fs::create_directories(dir + "/motions");
  EXPECT_TRUE(IgnoreList(dir).empty());
  std::ofstream(dir + "/ignore_list.txt") << " x_1 \n\ny_2\r\n";
  EXPECT_EQ(IgnoreList(dir), (std::set<std::string>{"x_1", "y_2"}));
  EXPECT_EQ(IgnoreList(dir + "/motions"), (std::set<std::string>{"x_1", "y_2"}));
}

TEST(MotionSet, ExpandsFilesFoldersCorporaAndDatabasesInOrder) {
  const std::string dir = testing::ScratchDir();
  fs::create_directories(dir + "/corpus/motions");
  WriteDance(dir + "/corpus/motions/b.pkl", 1);
  WriteDance(dir + "/corpus/motions/a.npz", 2);
  WriteDance(dir + "/corpus/motions/skip.pkl", 3);
  std::ofstream(dir + "/corpus/motions/notes.txt") << "not a motion";
  std::ofstream(dir + "/corpus/ignore_list.txt") << "skip\n";
  WriteDance(dir + "/single.bvh", 4);
  storage::testdata::WriteSmallDatabase(dir + "/db");

  std::vector<std::string> notes;
  const std::vector<MotionEntry> entries =
      ExpandPaths({dir + "/single.bvh", dir + "/corpus", dir + "/db"}, "--gt", notes);
  ASSERT_EQ(entries.size(), 6u);  // 1 file, 2 of the corpus (1 ignored), 3 tracks
  EXPECT_EQ(entries[0].sequence, "single");
  EXPECT_EQ(entries[1].sequence, "a");
  EXPECT_EQ(entries[2].sequence, "b");
  EXPECT_EQ(entries[3].name, dir + "/db:track0");
  EXPECT_EQ(entries[5].track, 2);
  EXPECT_EQ(entries[3].database, entries[5].database);  // opened once
  EXPECT_TRUE(entries[3].file.empty());
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("skipped 1 sequence"), std::string::npos) << notes[0];
}

TEST(MotionSet, BadPathsGiveErrorsNamingThePathAndTheOption) {
  const std::string dir = testing::ScratchDir();
  std::vector<std::string> notes;
  ExpectError([&] { ExpandPaths({dir + "/missing"}, "--pred", notes); }, ErrorKind::kNotFound,
              "missing");
  std::ofstream(dir + "/song.wav") << "x";
  ExpectError([&] { ExpandPaths({dir + "/song.wav"}, "--pred", notes); }, ErrorKind::kUsage,
              "--pred");
  fs::create_directories(dir + "/empty");
  ExpectError([&] { ExpandPaths({dir + "/empty"}, "--gt", notes); }, ErrorKind::kInvalidInput,
              "empty");
  ExpectError([&] { ExpandPaths({}, "--gt", notes); }, ErrorKind::kInvalidInput, "--gt");
}

}  // namespace
}  // namespace choreo::eval
