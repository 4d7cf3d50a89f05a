// Random DP instances with the structure of real ones, for the DP solver's tests: candidates come
// in runs of consecutive segments of "tracks" (poses on a random walk, so D(k -> k+1) = 0 and D
// is a true distance), label histograms drawn from per-track styles, beat lengths around a
// tempo. Deterministic for a seed. In the search namespace, beside the solver it feeds.
#pragma once

#include <cstdint>
#include <vector>

#include "search/dp_solver.h"

namespace choreo::search {

struct SyntheticDpSettings {
  int steps = 60;        // input segments
  int candidates = 300;  // C (rounded down to whole tracks)
  int segments_per_track = 25;
  int bins = 32;
  int pose_dims = 8;
  double mean_length = 30;  // frames per beat
  bool initial_pose = true;
  std::uint64_t seed = 1;
};

struct SyntheticDp {
  std::vector<int> input_lengths;
  std::vector<float> input_pdfs;
  std::vector<int> candidate_lengths;
  std::vector<float> candidate_histograms;
  std::vector<float> transitions;
  std::vector<float> initial_costs;
  std::vector<int> tracks;  // C: the track of each candidate
  DpProblem problem;        // spans into the vectors above (do not copy SyntheticDp)

  SyntheticDp() = default;
  SyntheticDp(const SyntheticDp&) = delete;
  SyntheticDp& operator=(const SyntheticDp&) = delete;
};

void MakeSyntheticDp(const SyntheticDpSettings& settings, double pdf_epsilon, SyntheticDp* out);

}  // namespace choreo::search
