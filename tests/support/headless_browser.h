// Headless Chromium for end-to-end tests of the HTML preview, driven through the DevTools
// protocol over a pipe (--remote-debugging-pipe: no port, no network, no extra packages), and a
// PNG decoder (Cairo) to look at its screenshots.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace choreo::testing {

// A decoded image, pixels as 0xAARRGGBB (Cairo's ARGB32), row-major.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint32_t> pixels;
  std::uint32_t At(int x, int y) const { return pixels[std::size_t(y) * width + x]; }
};
// Throws std::runtime_error if `png` is not a PNG.
Image DecodePng(const std::string& png);

// $CHOREO_CHROMIUM, else /usr/bin/chromium (Debian's chromium package, which
// scripts/setup-debian.sh installs).
std::string ChromiumExecutable();

class HeadlessBrowser {
 public:
  // Starts Chromium headless with a fresh profile in `profile_dir` and a `width` x `height`
  // viewport. Throws std::runtime_error (failing the test) if Chromium is missing or does not
  // answer.
  HeadlessBrowser(const std::string& profile_dir, int width, int height);
  ~HeadlessBrowser();
  HeadlessBrowser(const HeadlessBrowser&) = delete;
  HeadlessBrowser& operator=(const HeadlessBrowser&) = delete;

  // Opens `url` and waits for its load event.
  void Navigate(const std::string& url, double timeout_seconds = 30);
  // Evaluates `expression` in the page (awaiting a returned promise) and returns its value as
  // JSON. A thrown exception becomes std::runtime_error.
  nlohmann::json Evaluate(const std::string& expression, double timeout_seconds = 30);
  // Polls `expression` until it is truthy; false on timeout.
  bool WaitFor(const std::string& expression, double timeout_seconds);
  // The viewport as PNG bytes.
  std::string Screenshot();

  // Console errors, uncaught exceptions and error log entries (failed loads, ...) so far.
  const std::vector<std::string>& Errors() const { return errors_; }
  const std::vector<std::string>& Warnings() const { return warnings_; }

 private:
  nlohmann::json Call(const std::string& method, const nlohmann::json& params, bool in_page,
                      double timeout_seconds);
  void Send(const nlohmann::json& message);
  // Reads messages until the response to `id` arrives; records events on the way.
  nlohmann::json WaitForResponse(int id, double timeout_seconds);
  bool WaitForEvent(const std::string& method, double timeout_seconds);
  bool ReadMessage(double timeout_seconds, nlohmann::json* message);
  void Record(const nlohmann::json& event);

  pid_t pid_ = -1;
  int to_browser_ = -1;
  int from_browser_ = -1;
  std::string buffer_;
  int next_id_ = 1;
  std::string session_;
  std::vector<nlohmann::json> pending_events_;
  std::vector<std::string> errors_;
  std::vector<std::string> warnings_;
};

}  // namespace choreo::testing
