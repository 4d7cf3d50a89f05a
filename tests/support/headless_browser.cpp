#include "tests/support/headless_browser.h"

#include <cairo.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "storage/base64.h"

namespace choreo::testing {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

struct PngReader {
  const std::string* data;
  std::size_t position = 0;
};

cairo_status_t ReadPngBytes(void* closure, unsigned char* out, unsigned int length) {
  auto* reader = static_cast<PngReader*>(closure);
  if (reader->position + length > reader->data->size()) return CAIRO_STATUS_READ_ERROR;
  std::memcpy(out, reader->data->data() + reader->position, length);
  reader->position += length;
  return CAIRO_STATUS_SUCCESS;
}

// The text of a console message's arguments.
std::string ConsoleText(const json& params) {
  std::string text;
  for (const json& arg : params.value("args", json::array())) {
    if (!text.empty()) text += ' ';
    if (arg.contains("value")) {
      text += arg["value"].is_string() ? arg["value"].get<std::string>() : arg["value"].dump();
    } else {
      text += arg.value("description", arg.value("type", std::string("?")));
    }
  }
  return text;
}

}  // namespace

Image DecodePng(const std::string& png) {
  PngReader reader{&png};
  cairo_surface_t* surface = cairo_image_surface_create_from_png_stream(ReadPngBytes, &reader);
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surface);
    throw std::runtime_error("not a PNG image");
  }
  cairo_surface_t* argb =
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, cairo_image_surface_get_width(surface),
                                 cairo_image_surface_get_height(surface));
  cairo_t* cr = cairo_create(argb);  // normalise any PNG layout to ARGB32
  cairo_set_source_surface(cr, surface, 0, 0);
  cairo_set_operator(cr, CAIRO_OPERATOR_SOURCE);
  cairo_paint(cr);
  cairo_destroy(cr);
  cairo_surface_flush(argb);
  Image image;
  image.width = cairo_image_surface_get_width(argb);
  image.height = cairo_image_surface_get_height(argb);
  const int stride = cairo_image_surface_get_stride(argb);
  const unsigned char* data = cairo_image_surface_get_data(argb);
  image.pixels.resize(std::size_t(image.width) * image.height);
  for (int y = 0; y < image.height; ++y) {
    std::memcpy(&image.pixels[std::size_t(y) * image.width], data + std::size_t(y) * stride,
                std::size_t(image.width) * 4);
  }
  cairo_surface_destroy(argb);
  cairo_surface_destroy(surface);
  return image;
}

std::string ChromiumExecutable() {
  if (const char* env = std::getenv("CHOREO_CHROMIUM"); env && *env) return env;
  return "/usr/bin/chromium";
}

HeadlessBrowser::HeadlessBrowser(const std::string& profile_dir, int width, int height) {
  const std::string executable = ChromiumExecutable();
  if (::access(executable.c_str(), X_OK) != 0) {
    throw std::runtime_error("Chromium not found at " + executable +
                             ": run scripts/setup-debian.sh (it installs Debian's chromium)");
  }
  ::signal(SIGPIPE, SIG_IGN);  // a browser that died must fail the test, not kill it
  int commands[2], replies[2];
  if (::pipe(commands) != 0 || ::pipe(replies) != 0) throw std::runtime_error("pipe() failed");
  std::vector<std::string> args = {
      executable,
      "--headless",
      "--no-sandbox",
      "--disable-gpu",
      "--disable-background-networking",
      "--disable-quic",
      "--no-first-run",
      "--disable-component-update",
      "--disable-sync",
      "--disable-dev-shm-usage",
      "--hide-scrollbars",
      "--mute-audio",
      "--autoplay-policy=no-user-gesture-required",
      "--user-data-dir=" + profile_dir,
      "--window-size=" + std::to_string(width) + "," + std::to_string(height),
      "--remote-debugging-pipe",
      "about:blank",
  };
  const std::string log_path = profile_dir + ".log";
  std::vector<char*> argv;  // built before fork: the child may only make async-signal-safe calls
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork() failed");
  if (pid_ == 0) {
    ::setpgid(0, 0);  // its own process group, so the whole browser can be stopped at once
    // The browser reads commands on fd 3 and writes replies on fd 4. Move the pipe ends above
    // 4 first so the dup2s below cannot clobber one another.
    const int in = ::fcntl(commands[0], F_DUPFD, 10);
    const int out = ::fcntl(replies[1], F_DUPFD, 10);
    ::dup2(in, 3);
    ::dup2(out, 4);
    const int log = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (log >= 0) {
      ::dup2(log, 1);
      ::dup2(log, 2);
    }
    for (int fd = 5; fd < 1024; ++fd) ::close(fd);
    ::execv(executable.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(commands[0]);
  ::close(replies[1]);
  to_browser_ = commands[1];
  from_browser_ = replies[0];

  const json target = Call("Target.createTarget", {{"url", "about:blank"}}, false, 30);
  const json attached = Call("Target.attachToTarget",
                             {{"targetId", target.at("targetId")}, {"flatten", true}}, false, 30);
  session_ = attached.at("sessionId").get<std::string>();
  for (const char* domain : {"Runtime.enable", "Log.enable", "Page.enable"}) {
    Call(domain, json::object(), true, 30);
  }
  Call("Emulation.setDeviceMetricsOverride",
       {{"width", width}, {"height", height}, {"deviceScaleFactor", 1}, {"mobile", false}}, true,
       30);
}

HeadlessBrowser::~HeadlessBrowser() {
  if (pid_ > 0) {
    try {
      Send({{"id", next_id_++}, {"method", "Browser.close"}, {"params", json::object()}});
    } catch (...) {
    }
    const auto start = Clock::now();
    int status = 0;
    while (::waitpid(pid_, &status, WNOHANG) == 0) {
      if (SecondsSince(start) > 5) {
        ::kill(-pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ::kill(-pid_, SIGKILL);  // helpers (renderer, GPU process) of our browser, if any are left
  }
  if (to_browser_ >= 0) ::close(to_browser_);
  if (from_browser_ >= 0) ::close(from_browser_);
}

void HeadlessBrowser::Send(const json& message) {
  const std::string text = message.dump() + '\0';
  std::size_t sent = 0;
  while (sent < text.size()) {
    const ssize_t n = ::write(to_browser_, text.data() + sent, text.size() - sent);
    if (n <= 0) throw std::runtime_error("Chromium closed its DevTools pipe");
    sent += std::size_t(n);
  }
}

bool HeadlessBrowser::ReadMessage(double timeout_seconds, json* message) {
  const auto start = Clock::now();
  for (;;) {
    const std::size_t end = buffer_.find('\0');
    if (end != std::string::npos) {
      *message = json::parse(buffer_.substr(0, end));
      buffer_.erase(0, end + 1);
      return true;
    }
    const double left = timeout_seconds - SecondsSince(start);
    if (left <= 0) return false;
    pollfd fd{from_browser_, POLLIN, 0};
    if (::poll(&fd, 1, static_cast<int>(left * 1000) + 1) <= 0) continue;
    char chunk[1 << 16];
    const ssize_t n = ::read(from_browser_, chunk, sizeof(chunk));
    if (n <= 0) throw std::runtime_error("Chromium closed its DevTools pipe");
    buffer_.append(chunk, std::size_t(n));
  }
}

void HeadlessBrowser::Record(const json& event) {
  const std::string method = event.value("method", std::string());
  const json& params = event.contains("params") ? event.at("params") : json::object();
  if (method == "Runtime.consoleAPICalled") {
    const std::string type = params.value("type", std::string());
    if (type == "error" || type == "assert")
      errors_.push_back("console." + type + ": " + ConsoleText(params));
    if (type == "warning") warnings_.push_back("console.warn: " + ConsoleText(params));
  } else if (method == "Runtime.exceptionThrown") {
    const json& details = params.value("exceptionDetails", json::object());
    std::string text = details.value("text", std::string("exception"));
    if (details.contains("exception")) {
      text += " " + details["exception"].value("description", std::string());
    }
    errors_.push_back("uncaught: " + text);
  } else if (method == "Log.entryAdded") {
    const json& entry = params.value("entry", json::object());
    const std::string level = entry.value("level", std::string());
    const std::string text = entry.value("source", std::string()) + ": " +
                             entry.value("text", std::string()) + " " +
                             entry.value("url", std::string());
    if (level == "error") errors_.push_back("log: " + text);
    if (level == "warning") warnings_.push_back("log: " + text);
  }
  if (pending_events_.size() < 1000) pending_events_.push_back(event);
}

json HeadlessBrowser::WaitForResponse(int id, double timeout_seconds) {
  const auto start = Clock::now();
  json message;
  for (;;) {
    const double left = timeout_seconds - SecondsSince(start);
    if (left <= 0 || !ReadMessage(left, &message)) {
      throw std::runtime_error("Chromium did not answer DevTools call " + std::to_string(id) +
                               " within " + std::to_string(timeout_seconds) + " s");
    }
    if (message.contains("id")) {
      if (message.at("id").get<int>() == id) return message;
      continue;
    }
    Record(message);
  }
}

json HeadlessBrowser::Call(const std::string& method, const json& params, bool in_page,
                           double timeout_seconds) {
  const int id = next_id_++;
  json message = {{"id", id}, {"method", method}, {"params", params}};
  if (in_page) message["sessionId"] = session_;
  Send(message);
  const json reply = WaitForResponse(id, timeout_seconds);
  if (reply.contains("error")) {
    throw std::runtime_error("DevTools " + method + " failed: " + reply.at("error").dump());
  }
  return reply.value("result", json::object());
}

bool HeadlessBrowser::WaitForEvent(const std::string& method, double timeout_seconds) {
  const auto start = Clock::now();
  for (;;) {
    for (auto it = pending_events_.begin(); it != pending_events_.end(); ++it) {
      if (it->value("method", std::string()) == method) {
        pending_events_.erase(it);
        return true;
      }
    }
    const double left = timeout_seconds - SecondsSince(start);
    json message;
    if (left <= 0 || !ReadMessage(left, &message)) return false;
    if (!message.contains("id")) Record(message);
  }
}

void HeadlessBrowser::Navigate(const std::string& url, double timeout_seconds) {
  pending_events_.clear();
  const json result = Call("Page.navigate", {{"url", url}}, true, timeout_seconds);
  if (result.contains("errorText")) {
    throw std::runtime_error("Chromium could not open " + url + ": " + result.dump());
  }
  if (!WaitForEvent("Page.loadEventFired", timeout_seconds)) {
    throw std::runtime_error(url + " did not finish loading within " +
                             std::to_string(timeout_seconds) + " s");
  }
}

json HeadlessBrowser::Evaluate(const std::string& expression, double timeout_seconds) {
  const json result =
      Call("Runtime.evaluate",
           {{"expression", expression}, {"awaitPromise", true}, {"returnByValue", true}}, true,
           timeout_seconds);
  if (result.contains("exceptionDetails")) {
    throw std::runtime_error("page threw evaluating `" + expression +
                             "`: " + result.at("exceptionDetails").dump());
  }
  return result.at("result").value("value", json());
}

bool HeadlessBrowser::WaitFor(const std::string& expression, double timeout_seconds) {
  const auto start = Clock::now();
  for (;;) {
    const json value = Evaluate("!!(" + expression + ")", timeout_seconds);
    if (value.is_boolean() && value.get<bool>()) return true;
    if (SecondsSince(start) > timeout_seconds) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

std::string HeadlessBrowser::Screenshot() {
  const json result = Call("Page.captureScreenshot", {{"format", "png"}}, true, 60);
  return storage::Base64Decode(result.at("data").get<std::string>());
}

}  // namespace choreo::testing
