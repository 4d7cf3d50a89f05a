// Seam metrics, which the published set lacks: how a stitched dance behaves at its junctions,
// measured against the source dances' own frame-to-frame distribution.
//
// Inputs: FK joint positions of the dance and its junctions. A junction is the output frame f
// where a new piece starts (the seam is the step from frame f-1 to f), and whether a transition
// was blended there. For a choreo dance the junctions are the starts of its beat intervals after
// the first (from the provenance JSON, see docs/eval.md); consecutive-in-source intervals count
// as junctions without a transition.
//
// Per step f (frames f-1 -> f), the same measure for seams and for every step of the sources:
//   jump(f) = max_j |p[f, j] - p[f-1, j]|                            metres per frame
//   jerk(f) = max over the third-difference stencils t in {f-1, f, f+1} that fit in the clip of
//             max_j |p[t+1] - 3 p[t] + 3 p[t-1] - p[t-2]| * fps^3    metres per second^3
// (every stencil whose differences include the step), so a junction is compared with ordinary
// steps measured the same way.
#pragma once

#include <string>
#include <vector>

#include "core/motion/motion.h"

namespace choreo::metrics {

inline constexpr int kSeamMinFrames = 4;  // one third difference per step

struct Junction {
  int frame = 0;            // first frame of the new piece, 1..T-1
  bool transition = false;  // a transition was blended across it
};

struct SeamSettings {
  double outlier_percentile = 99.0;  // of the sources' steps; range (0, 100]
  void Validate() const;             // throws Error(kUsage)
};

// jump and jerk of every step f = 1..T-1 (index f-1). Needs kSeamMinFrames frames.
struct StepMeasures {
  std::vector<double> jump;
  std::vector<double> jerk;
};
StepMeasures MeasureSteps(const motion::JointPositions& joints, double fps);

// The sources' distribution of step measures (all steps of every source dance, sorted).
class SeamReference {
 public:
  void Add(const StepMeasures& steps);
  void Finish();  // sorts; call after the last Add
  std::size_t steps() const { return jump_.size(); }
  // numpy.percentile (linear interpolation), p in [0, 100]. Throws Error(kInvalidInput) if empty.
  double JumpPercentile(double p) const;
  double JerkPercentile(double p) const;
  // Share of source steps whose measure is <= value.
  double JumpRank(double value) const;
  double JerkRank(double value) const;

 private:
  std::vector<double> jump_, jerk_;
};

struct JunctionScore {
  int frame = 0;
  bool transition = false;
  double jump = 0, jerk = 0;
  double jump_rank = 0, jerk_rank = 0;  // share of source steps at or below it
};

// Scores of each junction of one dance. Throws Error(kInvalidInput) for a junction outside
// 1..T-1 (naming `what`).
std::vector<JunctionScore> ScoreJunctions(const StepMeasures& steps,
                                          const std::vector<Junction>& junctions,
                                          const SeamReference& reference, const std::string& what);

struct SeamSummary {
  int junctions = 0;
  int transitions = 0;
  double transition_share = 0;  // transitions / junctions (0 when there are none)
  double jump_median = 0, jump_max = 0, jerk_median = 0, jerk_max = 0;
  double reference_jump_median = 0, reference_jump_outlier = 0;  // the sources' p50 / p-outlier
  double reference_jerk_median = 0, reference_jerk_outlier = 0;
  double jump_outlier_share = 0;  // junctions whose jump exceeds reference_jump_outlier
  double jerk_outlier_share = 0;
  double outlier_percentile = 99.0;
};

// Summary over a pool of junction scores (one dance or a whole set).
SeamSummary SummarizeSeams(const std::vector<JunctionScore>& scores, const SeamReference& reference,
                           const SeamSettings& settings = {});

}  // namespace choreo::metrics
