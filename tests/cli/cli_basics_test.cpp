// The conventions every command follows: --help, --version, exit codes.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace choreo
