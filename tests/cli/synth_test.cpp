// `choreo synth`: usage errors exit 2 with a clear message, an unwritable output folder exits 1
// and writes nothing, and a good run writes the corpus and says where.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "storage/file_util.h"
#include "tests/support/test_support.h"

namespace choreo {
namespace {
namespace fs = std::filesystem;
using testing::RunChoreo;

TEST(CliSynth, MissingOutputIsAUsageError) {
  const auto r = RunChoreo({"synth", "--songs", "2"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--output"), std::string::npos) << r.err;
}

TEST(CliSynth, BadValuesAreUsageErrors) {
  const std::string dir = testing::ScratchDir() + "/out";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"synth", "-o", dir, "--songs", "0"},
        {"synth", "-o", dir, "--songs", "91"},
        {"synth", "-o", dir, "--dances-per-song", "many"},
        {"synth", "-o", dir, "--seconds", "1"},
        {"synth", "-o", dir, "--no-such-option"},
        {"synth", "-o", dir, "-j", "-3"}}) {
    const auto r = RunChoreo(args);
    EXPECT_EQ(r.exit_code, 2) << args[3] << ": " << r.err;
    EXPECT_FALSE(r.err.empty());
  }
  const auto r = RunChoreo({"synth", "-o", dir, "--songs", "91"});
  EXPECT_NE(r.err.find("--songs"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir));
}

TEST(CliSynth, UnwritableOutputFolderFailsAndWritesNothing) {
  const fs::path root = testing::ScratchDir();
  std::ofstream(root / "file") << "a file";
  const auto r = RunChoreo({"synth", "-o", (root / "file" / "corpus").string(), "--songs", "2"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find((root / "file").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("choreo:"), std::string::npos) << r.err;
  std::size_t entries = 0;
  for (const auto& e : fs::recursive_directory_iterator(root))
    entries += e.is_regular_file() || e.is_directory();
  EXPECT_EQ(entries, 1u) << "only the file the test made";
  const auto into_file = RunChoreo({"synth", "-o", (root / "file").string(), "--songs", "2"});
  EXPECT_EQ(into_file.exit_code, 1);
}

TEST(CliSynth, WritesACorpusAndSaysWhere) {
  const std::string dir = testing::ScratchDir() + "/corpus";
  const auto r = RunChoreo({"synth", "-o", dir, "--songs", "2", "--dances-per-song", "2",
                            "--seconds", "3", "--seed", "9", "-j", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 songs and 4 dances"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(dir), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(fs::path(dir) / "synth.json"));
  EXPECT_TRUE(fs::exists(fs::path(dir) / "music" / "mBR0.wav"));
  EXPECT_TRUE(fs::exists(fs::path(dir) / "motions" / "gBR_sBM_cAll_d01_mBR0_ch01.pkl"));
  // -q prints nothing on success.
  const auto quiet = RunChoreo({"synth", "-o", dir + "2", "--songs", "1", "--seconds", "2", "-q"});
  EXPECT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_TRUE(quiet.out.empty()) << quiet.out;
  EXPECT_TRUE(quiet.err.empty()) << quiet.err;
}

std::vector<std::string> FileNames(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) names.push_back(e.path().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(CliSynth, AnEarlierCorpusOfOtherSettingsIsReplacedOnlyWithForce) {
  const std::string dir = testing::ScratchDir() + "/corpus";
  const std::vector<std::string> first = {"synth",   "-q", "-o",        dir,
                                          "--songs", "2",  "--seconds", "2"};
  ASSERT_EQ(RunChoreo(first).exit_code, 0);
  const std::string manifest = storage::ReadFile(dir + "/synth.json");
  const std::vector<std::string> names = FileNames(dir);
  const auto refused = RunChoreo({"synth", "-o", dir, "--songs", "3", "--seconds", "2"});
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find(dir + ": holds an earlier `choreo synth` corpus"), std::string::npos)
      << refused.err;
  EXPECT_NE(refused.err.find("--songs 3 (it has 2)"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--force"), std::string::npos) << refused.err;
  EXPECT_EQ(storage::ReadFile(dir + "/synth.json"), manifest);
  EXPECT_EQ(FileNames(dir), names) << "nothing added or removed";
  EXPECT_EQ(RunChoreo(first).exit_code, 0) << "the same settings again";
  EXPECT_EQ(storage::ReadFile(dir + "/synth.json"), manifest);
  const auto forced =
      RunChoreo({"synth", "-q", "-o", dir, "--songs", "3", "--seconds", "2", "--force"});
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_NE(storage::ReadFile(dir + "/synth.json"), manifest);
}

TEST(CliSynth, HelpNamesTheOptions) {
  const auto r = RunChoreo({"synth", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* option : {"--output", "--songs", "--dances-per-song", "--seconds", "--seed",
                             "--force", "--threads"}) {
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
  }
}

}  // namespace
}  // namespace choreo
