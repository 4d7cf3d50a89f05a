// `choreo render`: a contact sheet PNG from a motion file.
#include <gtest/gtest.h>

#include <filesystem>

#include "storage/file_util.h"
#include "tests/support/headless_browser.h"
#include "tests/support/synthetic_media.h"
#include "tests/support/test_support.h"

namespace choreo {
namespace {

using testing::RunChoreo;

TEST(RenderCommand, DrawsTheRequestedPoses) {
  const std::string dir = testing::ScratchDir();
  testing::WriteSyntheticDance(dir + "/dance.pkl", 200);
  const auto r = RunChoreo({"render", dir + "/dance.pkl", "-o", dir + "/sheet.png", "--frames", "4",
                            "--every", "50", "--panel-size", "120"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("4 poses every 50 frames"), std::string::npos) << r.out;
  const testing::Image image = testing::DecodePng(storage::ReadFile(dir + "/sheet.png"));
  EXPECT_EQ(image.width, 4 * 120);
  EXPECT_EQ(image.height, 30 + 120 * 13 / 9) << "a title line and one row of panels";
}

TEST(RenderCommand, BadArgumentsAndInput) {
  const std::string dir = testing::ScratchDir();
  testing::WriteSyntheticDance(dir + "/dance.pkl", 20);
  EXPECT_EQ(
      RunChoreo({"render", dir + "/dance.pkl", "-o", dir + "/a.png", "--frames", "0"}).exit_code,
      2);
  EXPECT_EQ(
      RunChoreo({"render", dir + "/dance.pkl", "-o", dir + "/a.png", "--every", "-3"}).exit_code,
      2);
  const auto r = RunChoreo({"render", dir + "/none.pkl", "-o", dir + "/a.png"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("none.pkl"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.png"));
}

}  // namespace
}  // namespace choreo
