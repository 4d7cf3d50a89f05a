// End to end: `choreo preview` writes a page, headless Chromium (Debian's chromium, installed by
// scripts/setup-debian.sh) opens it; the test seeks, reads the displayed time, and checks from
// screenshots that the figure is drawn and moves. Then the page's own frame-rate measurement of a
// 5-minute dance. Chromium missing is a failure, never a skip.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "storage/file_util.h"
#include "tests/support/headless_browser.h"
#include "tests/support/synthetic_media.h"
#include "tests/support/test_support.h"

namespace choreo {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::HeadlessBrowser;
using testing::Image;

constexpr int kWidth = 960;
constexpr int kHeight = 640;

struct Rect {
  int x0, y0, x1, y1;
  bool Contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

Rect RectOf(HeadlessBrowser& browser, const std::string& id) {
  const json r = browser.Evaluate("(() => { const r = document.getElementById('" + id +
                                  "').getBoundingClientRect(); return [r.left, r.top, r.right, "
                                  "r.bottom]; })()");
  return {int(r[0].get<double>()), int(r[1].get<double>()), int(r[2].get<double>() + 0.99),
          int(r[3].get<double>() + 0.99)};
}

// The figure in a screenshot: pixels of its left (blue) and right (orange) colours inside the 3D
// view, leaving out the text overlays. The floor, grid, sky, beat ring and text are all far from
// these hues.
struct Figure {
  int left = 0;
  int right = 0;
  std::vector<bool> mask;  // over the view rectangle
};

Figure FindFigure(const Image& image, const Rect& view, const std::vector<Rect>& overlays) {
  Figure figure;
  for (int y = view.y0; y < view.y1; ++y) {
    for (int x = view.x0; x < view.x1; ++x) {
      bool hit = false;
      bool covered = false;
      for (const Rect& o : overlays) covered = covered || o.Contains(x, y);
      if (!covered && x < image.width && y < image.height) {
        // Blue (74,144,226) and orange (245,166,35), lit or shaded; the beat ring's yellow has
        // r - g < 35, the grid's blue-grey b - r < 70.
        const std::uint32_t p = image.At(x, y);
        const int r = (p >> 16) & 0xff, g = (p >> 8) & 0xff, b = p & 0xff;
        if (b - r >= 70 && b - g >= 30 && b >= 110) ++figure.left, hit = true;
        if (r - b >= 90 && r - g >= 35 && r >= 110) ++figure.right, hit = true;
      }
      figure.mask.push_back(hit);
    }
  }
  return figure;
}

// Fraction of the union of two figures' pixels that only one of them covers.
double Difference(const Figure& a, const Figure& b) {
  int either = 0, one = 0;
  for (std::size_t i = 0; i < a.mask.size(); ++i) {
    either += a.mask[i] || b.mask[i];
    one += a.mask[i] != b.mask[i];
  }
  return either > 0 ? double(one) / either : 0.0;
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += "\n  " + line;
  return text;
}

std::string WriteDance(const std::string& dir, int frames) {
  testing::WriteSyntheticDance(dir + "/dance.pkl", frames);
  return dir + "/dance.pkl";
}

TEST(PreviewBrowser, SeeksDrawsTheMovingFigureAndPlaysWithTheSong) {
  const std::string dir = testing::ScratchDir();
  const std::string motion = WriteDance(dir, 600);  // 10 s
  testing::WriteSyntheticSong(dir + "/song.wav", 10.0);
  json segments = json::array();
  for (int i = 0; i < 20; ++i) {
    const int start = 30 * i;
    segments.push_back(
        {{"start_frame", start},
         {"end_frame", std::min(start + 30, 599)},
         {"track", i < 10 ? "gBR_sBM_cAll_d04_mBR0_ch01" : "gJS_sBM_cAll_d03_mJS2_ch07"},
         {"source_first_frame", 200 + start},
         {"source_last_frame", 230 + start},
         {"stretch", 1.0},
         {"transition", i == 10}});
  }
  storage::WriteFileAtomically(dir + "/prov.json", json({{"segments", segments}}).dump());
  const std::string html = dir + "/preview.html";
  const auto made = testing::RunChoreo({"preview", motion, "--song", dir + "/song.wav",
                                        "--provenance", dir + "/prov.json", "-o", html});
  ASSERT_EQ(made.exit_code, 0) << made.err;

  HeadlessBrowser browser(dir + "/profile", kWidth, kHeight);
  browser.Navigate("file://" + fs::absolute(html).string() + "#t=1");
  ASSERT_TRUE(browser.WaitFor("document.documentElement.dataset.ready === '1'", 30))
      << "the page never became ready; errors:" << Joined(browser.Errors());
  const Rect view = RectOf(browser, "view");
  const std::vector<Rect> overlays = {RectOf(browser, "info"), RectOf(browser, "hud")};
  EXPECT_GT(view.x1 - view.x0, kWidth / 2);
  EXPECT_GT(view.y1 - view.y0, kHeight / 2);

  // Seek through the URL the way a user would link to a moment (#t=SECONDS), then back to the
  // first time: the picture must change between times and be the same for the same time.
  const double times[] = {1.0, 3.5, 6.25, 8.0, 1.0};
  const char* shown[] = {"0:01.00 / 0:09.98", "0:03.50 / 0:09.98", "0:06.25 / 0:09.98",
                         "0:08.00 / 0:09.98", "0:01.00 / 0:09.98"};
  const int frames[] = {60, 210, 375, 480, 60};
  std::vector<Figure> figures;
  for (int i = 0; i < 5; ++i) {
    if (i > 0) {
      char hash[64];
      std::snprintf(hash, sizeof(hash), "t=%g", times[i]);
      browser.Evaluate(std::string("new Promise(done => { location.hash = '") + hash +
                       "'; requestAnimationFrame(() => requestAnimationFrame(done)); })");
    }
    const json state = browser.Evaluate("window.choreo.state()");
    EXPECT_NEAR(state["time"].get<double>(), times[i], 1e-9);
    EXPECT_EQ(browser.Evaluate("document.getElementById('time').textContent"), shown[i]);
    EXPECT_EQ(browser.Evaluate("document.getElementById('frame').textContent"),
              "frame " + std::to_string(frames[i]) + " / 599");
    EXPECT_NEAR(state["song_time"].get<double>(), times[i], 1e-3) << "the song seeks along";
    const std::string png = browser.Screenshot();
    if (i == 1)
      storage::WriteFileAtomically(dir + "/seek-3.5.png", png);  // for a person to look at
    const Image image = testing::DecodePng(png);
    ASSERT_EQ(image.width, kWidth);
    ASSERT_EQ(image.height, kHeight);
    figures.push_back(FindFigure(image, view, overlays));
    // Both sides are drawn, though the far one may be mostly hidden behind the near one.
    EXPECT_GT(figures.back().left, 150) << "no left side (blue) drawn at t=" << times[i];
    EXPECT_GT(figures.back().right, 150) << "no right side (orange) drawn at t=" << times[i];
    EXPECT_GT(figures.back().left + figures.back().right, 1500) << "no figure at t=" << times[i];
    EXPECT_LT(figures.back().left + figures.back().right,
              (view.x1 - view.x0) * (view.y1 - view.y0) / 8)
        << "the figure colours flood the view at t=" << times[i];
  }
  for (int i = 1; i < 4; ++i) {
    EXPECT_GT(Difference(figures[i - 1], figures[i]), 0.3)
        << "the figure did not move from t=" << times[i - 1] << " to t=" << times[i];
  }
  EXPECT_LT(Difference(figures[0], figures[4]), 0.01) << "t=1 drawn twice must look the same";

  // The provenance panel names the current segment's source and the seam.
  browser.Evaluate(
      "new Promise(done => { location.hash = 't=5.1'; "
      "requestAnimationFrame(() => requestAnimationFrame(done)); })");
  const std::string segment =
      browser.Evaluate("document.getElementById('segment').textContent").get<std::string>();
  EXPECT_NE(segment.find("segment 11 / 20"), std::string::npos) << segment;
  EXPECT_NE(segment.find("gJS_sBM_cAll_d03_mJS2_ch07"), std::string::npos) << segment;
  EXPECT_NE(segment.find("source frames 500"), std::string::npos) << segment;
  EXPECT_NE(segment.find("seam"), std::string::npos) << segment;

  // Play: the clock runs and follows the song.
  browser.Evaluate(
      "new Promise(done => { location.hash = 't=2'; "
      "requestAnimationFrame(() => requestAnimationFrame(done)); })");
  browser.Evaluate("document.getElementById('play').click()");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const json playing = browser.Evaluate("window.choreo.state()");
  browser.Evaluate("document.getElementById('play').click()");
  EXPECT_TRUE(playing["playing"].get<bool>());
  EXPECT_TRUE(playing["song"].get<bool>()) << "the embedded song loaded";
  const double t = playing["time"].get<double>();
  EXPECT_GT(t, 2.3) << "the clock did not run";
  EXPECT_LT(t, 4.5);
  EXPECT_FALSE(playing["song_paused"].get<bool>());
  EXPECT_NEAR(t, playing["song_time"].get<double>(), 0.3) << "the clock follows the song";
  const json paused = browser.Evaluate("window.choreo.state()");
  EXPECT_FALSE(paused["playing"].get<bool>());

  EXPECT_TRUE(browser.Errors().empty()) << "console errors:" << Joined(browser.Errors());
  if (!browser.Warnings().empty())
    std::printf("page warnings:%s\n", Joined(browser.Warnings()).c_str());
}

TEST(PreviewBrowser, FiveMinuteDanceStaysAbove30FramesPerSecond) {
  const std::string dir = testing::ScratchDir();
  const std::string motion = WriteDance(dir, 18000);  // 5 minutes at 60 fps
  const std::string html = dir + "/long.html";
  const auto made = testing::RunChoreo({"preview", motion, "-o", html});
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const auto bytes = fs::file_size(html);
  std::printf("5-minute dance (18000 frames, no audio): page %.2f MB\n", bytes / 1e6);
  ::testing::Test::RecordProperty("page_bytes", std::to_string(bytes));
  EXPECT_LE(bytes, 5'000'000u);

  HeadlessBrowser browser(dir + "/profile", kWidth, kHeight);
  browser.Navigate("file://" + fs::absolute(html).string() + "?bench=4");
  ASSERT_TRUE(browser.WaitFor("document.documentElement.dataset.bench === 'done'", 90))
      << "the benchmark did not finish; errors:" << Joined(browser.Errors());
  const json result = json::parse(
      browser.Evaluate("document.getElementById('bench').textContent").get<std::string>());
  const double fps = result["fps"].get<double>();
  std::printf(
      "page-measured frame rate while playing: %.1f fps (render median %.2f ms, p95 %.2f ms; "
      "200 random seeks: median %.2f ms, max %.2f ms)\n",
      fps, result["render_ms_median"].get<double>(), result["render_ms_p95"].get<double>(),
      result["seek_render_ms_median"].get<double>(), result["seek_render_ms_max"].get<double>());
  ::testing::Test::RecordProperty("fps", std::to_string(fps));
  EXPECT_GE(fps, 30.0);
  EXPECT_EQ(result["dance_frames"], 18000);
  EXPECT_GT(result["played_to"].get<double>(), 2.0) << "it measured playback, not an idle page";
  EXPECT_GE(result["frames_presented"].get<int>(), 4 * 30);
  EXPECT_TRUE(browser.Errors().empty()) << "console errors:" << Joined(browser.Errors());
}

}  // namespace
}  // namespace choreo
