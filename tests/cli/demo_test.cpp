// `choreo demo`: makes the synthetic corpus in its work folder and runs the pipeline as far as
// this build has it, saying where it stopped and where the outputs are.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/test_support.h"

namespace choreo {
namespace {
namespace fs = std::filesystem;
using testing::RunChoreo;

TEST(CliDemo, MakesTheCorpusAndSaysWhatIsNext) {
  const fs::path work = testing::ScratchDir() + "/demo";
  const auto r = RunChoreo({"demo", "-o", work.string()});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("[1/"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(work / "corpus" / "synth.json"));
  EXPECT_NE(r.out.find((work / "corpus").string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("song to dance to: " + (work / "corpus" / "music").string()),
            std::string::npos)
      << r.out;
  // Until every step exists, it says where it stopped; afterwards it names a dance file.
  EXPECT_TRUE(r.out.find("stopping here") != std::string::npos ||
              r.out.find("dance") != std::string::npos)
      << r.out;
}

TEST(CliDemo, MissingSongIsAnErrorNamingIt) {
  const fs::path work = testing::ScratchDir() + "/demo";
  const auto r = RunChoreo({"demo", "-o", work.string(), "--song", (work / "nope.wav").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("nope.wav"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(work / "corpus"));
}

}  // namespace
}  // namespace choreo
