// `choreo demo`: synth -> index -> generate in its work folder, saying where the outputs are.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/test_support.h"

namespace choreo {
namespace {
namespace fs = std::filesystem;
using testing::RunChoreo;

TEST(CliDemo, RunsThePipelineToADanceAndItsPreview) {
  const fs::path work = testing::ScratchDir() + "/demo";
  const auto r = RunChoreo({"demo", "-o", work.string()});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("[1/"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(work / "corpus" / "synth.json"));
  EXPECT_NE(r.out.find((work / "corpus").string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("song to dance to: " + (work / "corpus" / "music").string()),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("[3/3] generate"), std::string::npos) << r.out;
  for (const char* name : {"dance.bvh", "dance.bvh.provenance.json", "dance.png", "preview.html"}) {
    EXPECT_TRUE(fs::is_regular_file(work / name)) << name;
    EXPECT_NE(r.out.find((work / name).string()), std::string::npos) << name << "\n" << r.out;
  }
  EXPECT_TRUE(fs::is_regular_file(work / "db" / "manifest.json"));
  // The dance is as long as the song: the demo's songs last 12 s, 720 frames at 60 fps.
  const auto info = RunChoreo({"info", (work / "dance.bvh").string()});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("frames        720\n"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("60 fps"), std::string::npos) << info.out;
}

TEST(CliDemo, QuietPrintsNothingAndStillMakesTheDance) {
  const fs::path work = testing::ScratchDir() + "/demo";
  const auto r = RunChoreo({"demo", "-o", work.string(), "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(fs::is_regular_file(work / "preview.html"));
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
