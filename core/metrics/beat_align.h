// BeatAlign score (Bailando utils/beat_align_score.py BA; REFERENCE.md 1.5):
//   BA = (1/|B_music|) sum_{b in B_music} exp(-min_{d in B_dance} (d - b)^2 / (2 sigma^2))
// with sigma = 3 frames at 60 fps (50 ms). Bailando sums over the music beats (each music beat
// takes its nearest kinematic beat). FACT's paper averages over the kinematic beats instead; that
// direction is available but its numbers are not comparable with Bailando-style BAS.
#pragma once

#include <vector>

namespace choreo::metrics {

enum class BeatAlignDirection {
  kMusicToDance,  // Bailando (and EDGE, and the paper's Table II): mean over music beats
  kDanceToMusic,  // FACT paper: mean over kinematic beats
};

struct BeatAlignSettings {
  double sigma_frames = 3.0;  // range (0, 1000]
  BeatAlignDirection direction = BeatAlignDirection::kMusicToDance;

  void Validate() const;  // throws Error(kUsage)
};

// Beats are frame indices at the same rate. The averaged-over set must not be empty (throws
// Error(kInvalidInput)); an empty other set scores 0 (no beat is near anything; Bailando's
// np.min would raise).
double BeatAlignScore(const std::vector<int>& music_beats, const std::vector<int>& dance_beats,
                      const BeatAlignSettings& settings = {});

// Music beats as Bailando feeds them to BA: those with index < limit, where limit is the length
// of the kinetic velocity curve (frames - 1) of the motion (get_mb truncates the one-hot).
std::vector<int> BeatsBefore(const std::vector<int>& beats, int limit);

}  // namespace choreo::metrics
