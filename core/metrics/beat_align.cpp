#include "core/metrics/beat_align.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "core/error.h"

namespace choreo::metrics {

void BeatAlignSettings::Validate() const {
  Require(std::isfinite(sigma_frames) && sigma_frames > 0 && sigma_frames <= 1000,
          ErrorKind::kUsage,
          "BeatAlign: sigma must be in (0, 1000] frames, got " + std::to_string(sigma_frames));
}

std::vector<int> BeatsBefore(const std::vector<int>& beats, int limit) {
  std::vector<int> out;
  for (int b : beats) {
    if (b >= 0 && b < limit) out.push_back(b);
  }
  return out;
}

double BeatAlignScore(const std::vector<int>& music_beats, const std::vector<int>& dance_beats,
                      const BeatAlignSettings& settings) {
  settings.Validate();
  const bool over_music = settings.direction == BeatAlignDirection::kMusicToDance;
  const std::vector<int>& outer = over_music ? music_beats : dance_beats;
  const std::vector<int>& inner = over_music ? dance_beats : music_beats;
  Require(!outer.empty(), ErrorKind::kInvalidInput,
          std::string("BeatAlign: no ") + (over_music ? "music" : "kinematic") +
              " beats to average over");
  const double sigma2 = settings.sigma_frames * settings.sigma_frames;
  double sum = 0.0;
  for (int b : outer) {
    if (inner.empty()) continue;  // exp(-inf) = 0
    std::int64_t best = std::numeric_limits<std::int64_t>::max();
    for (int d : inner) {
      const std::int64_t diff = std::int64_t(d) - b;
      best = std::min(best, diff * diff);
    }
    // Bailando: np.exp(-min / 2 / 9), evaluated left to right.
    sum += std::exp(-double(best) / 2.0 / sigma2);
  }
  return sum / double(outer.size());
}

}  // namespace choreo::metrics
