#include "preview/contact_sheet.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "storage/file_util.h"
#include "tests/support/headless_browser.h"
#include "tests/support/synthetic_media.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {

using testing::Image;

// Pixels of the figure's colours (left blue, right orange, spine grey-blue) in a rectangle:
// anything clearly darker than the pale panel.
int FigurePixels(const Image& image, int x0, int y0, int x1, int y1, std::vector<bool>* mask) {
  int count = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const std::uint32_t p = image.At(x, y);
      const int r = (p >> 16) & 0xff, g = (p >> 8) & 0xff, b = p & 0xff;
      const bool ink = std::min({r, g, b}) < 200 && std::max({r, g, b}) - std::min({r, g, b}) > 40;
      if (mask) mask->push_back(ink);
      count += ink;
    }
  }
  return count;
}

TEST(ContactSheet, WritesAPngWithOneDrawnPanelPerPose) {
  const std::string path = testing::ScratchDir() + "/sheet.png";
  const motion::Motion m = testing::SyntheticDance(300);
  ContactSheetOptions options;
  options.poses = 6;
  options.every = 40;
  options.columns = 3;
  options.panel_width = 150;
  options.panel_height = 220;
  options.title = "synthetic";
  const ContactSheetSummary s = WriteContactSheet(path, m, options);
  EXPECT_EQ(s.frames, (std::vector<int>{0, 40, 80, 120, 160, 200}));
  EXPECT_EQ(s.width, 450);
  EXPECT_EQ(s.height, 30 + 2 * 220);

  const Image image = testing::DecodePng(ReadFile(path));
  ASSERT_EQ(image.width, 450);
  ASSERT_EQ(image.height, 470);
  std::vector<std::vector<bool>> masks(6);
  for (int i = 0; i < 6; ++i) {
    const int x0 = (i % 3) * 150, y0 = 30 + (i / 3) * 220;
    // The figure area, above the time label.
    const int ink = FigurePixels(image, x0, y0, x0 + 150, y0 + 220 - 24, &masks[i]);
    EXPECT_GT(ink, 600) << "panel " << i << " is blank";
    EXPECT_LT(ink, 150 * 196 / 3) << "panel " << i << " is flooded";
  }
  for (int i = 1; i < 6; ++i) {
    int differ = 0;
    for (std::size_t k = 0; k < masks[i].size(); ++k) differ += masks[i][k] != masks[i - 1][k];
    EXPECT_GT(differ, 200) << "panels " << i - 1 << " and " << i << " show the same pose";
  }
}

TEST(ContactSheet, DefaultSpreadsThePosesOverTheWholeMotion) {
  const motion::Motion m = testing::SyntheticDance(701);
  ContactSheetSummary s;
  const std::string png = RenderContactSheetPng(m, {}, "m", &s);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_EQ(s.frames.size(), 8u);
  EXPECT_EQ(s.every, 100);
  EXPECT_EQ(s.frames.back(), 700);
  EXPECT_EQ(s.width, 8 * 180);

  // More poses than frames, or an interval that runs past the end: as many as fit.
  ContactSheetOptions many;
  many.poses = 50;
  RenderContactSheetPng(testing::SyntheticDance(5), many, "m", &s);
  EXPECT_EQ(s.frames, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(s.width, 5 * 180) << "one row of five";
  many.poses = 10;
  many.every = 30;
  RenderContactSheetPng(testing::SyntheticDance(100), many, "m", &s);
  EXPECT_EQ(s.frames, (std::vector<int>{0, 30, 60, 90}));
}

TEST(ContactSheet, BadInputIsAClearError) {
  const motion::Motion m = testing::SyntheticDance(50);
  ContactSheetOptions zero;
  zero.poses = 0;
  try {
    RenderContactSheetPng(m, zero);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
  }
  motion::Motion nan = m;
  nan.Rotation(7, 3).w() = std::nan("");
  try {
    RenderContactSheetPng(nan, {}, "broken.pkl");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput);
    EXPECT_NE(std::string(e.what()).find("broken.pkl"), std::string::npos) << e.what();
  }
  ContactSheetOptions late;
  late.first_frame = 50;
  EXPECT_THROW(RenderContactSheetPng(m, late), Error);
  EXPECT_FALSE(std::filesystem::exists(testing::ScratchDir() + "/x.png"));
}

// Cairo's and fontconfig's font caches are freed once all tests of this executable have run.
class ReleaseCaches : public ::testing::Environment {
 public:
  void TearDown() override { ReleaseContactSheetCaches(); }
};
const auto* const kReleaseCaches = ::testing::AddGlobalTestEnvironment(new ReleaseCaches);

}  // namespace
}  // namespace choreo::storage
