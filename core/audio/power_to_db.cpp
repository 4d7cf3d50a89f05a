#include "core/audio/power_to_db.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace choreo::audio {

void PowerToDbNoClip(float* values, std::size_t count, const PowerToDbSettings& settings) {
  const float ref_db = 10.0f * std::log10(std::max(settings.amin, settings.ref));
  for (std::size_t i = 0; i < count; ++i) {
    values[i] = 10.0f * std::log10(std::max(settings.amin, values[i])) - ref_db;
  }
}

void ClipDb(float* values, std::size_t count, float max_db, const PowerToDbSettings& settings) {
  if (settings.top_db < 0) return;
  const float floor_db = static_cast<float>(max_db - settings.top_db);
  for (std::size_t i = 0; i < count; ++i) values[i] = std::max(values[i], floor_db);
}

void PowerToDb(float* values, std::size_t count, const PowerToDbSettings& settings) {
  PowerToDbNoClip(values, count, settings);
  float max_db = -std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < count; ++i) max_db = std::max(max_db, values[i]);
  ClipDb(values, count, max_db, settings);
}

}  // namespace choreo::audio
