// The conventions every command follows: --help, --version, exit codes.
#include <gtest/gtest.h>

#include "tests/support/synthetic_media.h"
#include "tests/support/test_support.h"

namespace choreo {
namespace {

using testing::RunChoreo;

TEST(CliBasics, VersionNamesChoreoAndItsLibraries) {
  const auto result = RunChoreo({"--version"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  for (const char* name :
       {"choreo", "commit", "Eigen", "TBB", "FLANN", "HDF5", "libsndfile", "fftw", "soxr"}) {
    EXPECT_NE(result.out.find(name), std::string::npos) << name << " missing from\n" << result.out;
  }
}

TEST(CliBasics, HelpExitsZero) {
  const auto result = RunChoreo({"--help"});
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_NE(result.out.find("choreo"), std::string::npos);
}

TEST(CliBasics, UnknownCommandIsAUsageError) {
  const auto result = RunChoreo({"dance-badly"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("dance-badly"), std::string::npos) << result.err;
}

TEST(CliBasics, NoCommandIsAUsageError) {
  EXPECT_EQ(RunChoreo({}).exit_code, 2);
}

// -q: errors only. Commands that write a file print nothing at all.
TEST(CliBasics, QuietCommandsPrintNothing) {
  const std::string dir = testing::ScratchDir();
  testing::WriteSyntheticDance(dir + "/m.pkl", 120);
  testing::WriteSyntheticSong(dir + "/s.wav", 3.0);
  const std::vector<std::vector<std::string>> commands = {
      {"convert", "-q", dir + "/m.pkl", dir + "/m.bvh"},
      {"analyze", "-q", dir + "/s.wav", "-o", dir + "/s.h5"},
      {"synth", "-q", "-o", dir + "/corpus", "--songs", "2", "--dances-per-song", "1", "--seconds",
       "2"},
      {"index", "-q", dir + "/corpus", "-o", dir + "/db", "--clusters", "4", "--pca", "4"},
      {"render", "-q", dir + "/m.pkl", "-o", dir + "/m.png"},
  };
  for (const std::vector<std::string>& args : commands) {
    const auto result = RunChoreo(args);
    EXPECT_EQ(result.exit_code, 0) << args[0] << ": " << result.err;
    EXPECT_EQ(result.out, "") << args[0];
    EXPECT_EQ(result.err, "") << args[0];
  }
}

}  // namespace
}  // namespace choreo
