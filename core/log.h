// Minimal levelled logging to stderr. Library code warns through here (e.g. "silent audio, no
// beats"); the CLI sets the level from -q / -v. Thread-safe: one line is written atomically.
#pragma once

#include <sstream>
#include <string>

namespace choreo::log {

enum class Level { kQuiet = 0, kWarning = 1, kInfo = 2, kDebug = 3 };

void SetLevel(Level level);
Level GetLevel();
bool Enabled(Level level);
void Write(Level level, const std::string& message);

inline void Warn(const std::string& message) {
  Write(Level::kWarning, message);
}
inline void Info(const std::string& message) {
  Write(Level::kInfo, message);
}
inline void Debug(const std::string& message) {
  Write(Level::kDebug, message);
}

}  // namespace choreo::log
