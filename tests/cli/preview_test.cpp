// `choreo preview`: arguments, output and bad input (the page itself: preview_browser_test).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "storage/file_util.h"
#include "storage/smpl_pickle.h"
#include "tests/support/synthetic_media.h"
#include "tests/support/test_support.h"

namespace choreo {
namespace {

namespace fs = std::filesystem;
using testing::RunChoreo;

std::string WriteDance(const std::string& dir, int frames) {
  testing::WriteSyntheticDance(dir + "/dance.pkl", frames);
  return dir + "/dance.pkl";
}

TEST(PreviewCommand, WritesThePageAndReportsItsSize) {
  const std::string dir = testing::ScratchDir();
  const std::string motion = WriteDance(dir, 240);
  testing::WriteSyntheticSong(dir + "/song.flac", 4.0);
  storage::WriteFileAtomically(dir + "/prov.json",
                               R"({"segments": [{"start_frame": 0, "end_frame": 120, "track": "a"},
                                   {"start_frame": 120, "end_frame": 239, "track": "b"}]})");
  const auto r = RunChoreo({"preview", motion, "--song", dir + "/song.flac", "--provenance",
                            dir + "/prov.json", "-o", dir + "/out.html"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(dir + "/out.html"));
  const std::string html = storage::ReadFile(dir + "/out.html");
  EXPECT_NE(r.out.find("out.html"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("MB"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("240 frames"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 segments, 1 seams"), std::string::npos) << r.out;
  EXPECT_NE(html.find("\"mime\":\"audio/flac\""), std::string::npos);
  EXPECT_NE(html.find("\"track\":\"b\""), std::string::npos);
}

TEST(PreviewCommand, BadInputIsAClearError) {
  const std::string dir = testing::ScratchDir();
  const std::string good = WriteDance(dir, 30);

  storage::SmplPickle nan = storage::SmplFromMotion(testing::SyntheticDance(30), 1.0);
  nan.poses[5 * 72 + 7] = std::nan("");
  storage::WriteSmplPickle(dir + "/nan.pkl", nan);
  auto r = RunChoreo({"preview", dir + "/nan.pkl", "-o", dir + "/nan.html"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("nan.pkl"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("NaN"), std::string::npos) << r.err;

  // A 23-joint skeleton (69 axis-angle values a frame), written the way numpy pickles it.
  r = testing::RunShell(
      "/usr/bin/python3 -c \"import pickle, numpy as np; pickle.dump({"
      "'smpl_poses': np.zeros((10, 69), np.float32), "
      "'smpl_trans': np.zeros((10, 3), np.float32)}, open('" +
      dir + "/smplx.pkl', 'wb'), protocol=4)\"");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunChoreo({"preview", dir + "/smplx.pkl", "-o", dir + "/smplx.html"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("smplx.pkl"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("72"), std::string::npos) << "says what the skeleton should be: " << r.err;

  r = RunChoreo({"preview", good, "--song", dir + "/missing.wav", "-o", dir + "/song.html"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("missing.wav"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not found"), std::string::npos) << r.err;

  r = RunChoreo({"preview", dir + "/missing.pkl", "-o", dir + "/m.html"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("missing.pkl"), std::string::npos) << r.err;

  EXPECT_EQ(RunChoreo({"preview", good}).exit_code, 2) << "-o is required";
  for (const char* name : {"nan.html", "smplx.html", "song.html", "m.html"}) {
    EXPECT_FALSE(fs::exists(dir + "/" + name)) << name << " was written after an error";
  }
}

}  // namespace
}  // namespace choreo
