#include "core/log.h"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace choreo::log {
namespace {
std::atomic<Level> g_level{Level::kInfo};
std::mutex g_mutex;
}  // namespace

void SetLevel(Level level) {
  g_level = level;
}
Level GetLevel() {
  return g_level;
}
bool Enabled(Level level) {
  return static_cast<int>(level) <= static_cast<int>(g_level.load());
}

void Write(Level level, const std::string& message) {
  if (!Enabled(level)) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  const char* prefix = level == Level::kWarning ? "warning: " : "";
  std::fprintf(stderr, "%s%s\n", prefix, message.c_str());
}

}  // namespace choreo::log
