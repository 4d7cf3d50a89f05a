// Seam metrics, which the published set lacks: how a stitched dance behaves at its junctions,
// measured against the source dances' own frame-to-frame distribution.
//
// Inputs: FK joint positions of the dance and its junctions. A junction is the output frame f at
// which a new piece starts, and whether it needed a transition. choreo's beat intervals share
// their boundary frame (one piece's last frame is the next one's first), so a discontinuity can
// sit on either side of f: the measures look at both steps touching f. For a choreo dance the
// junctions are the starts of its pieces after the first (from the provenance JSON, see
// docs/eval.md); pieces that continue each other in the source are junctions that needed no
// transition.
//
// Per frame f, the same measure for junctions and for every frame of the sources:
//   jump(f) = max over the steps f-1 -> f and f -> f+1 (those inside the clip) of
//             max_j |p[s, j] - p[s-1, j]|                              metres per frame
//   jerk(f) = max over the third-difference stencils t = f-1 .. f+2 (2 <= t <= T-2) of
//             max_j |p[t+1] - 3 p[t] + 3 p[t-1] - p[t-2]| * fps^3      metres per second^3
// (every stencil that contains one of those two steps).
#pragma once

#include <string>
#include <vector>

#include "core/motion/motion.h"

namespace choreo::metrics {

inline constexpr int kSeamMinFrames = 4;  // a third difference near every frame

struct Junction {
  int frame = 0;            // first frame of the new piece, 1..T-1
  bool transition = false;  // it needed (and got) a transition
};

struct SeamSettings {
  double outlier_percentile = 99.0;  // of the sources' frames; range (0, 100]
  void Validate() const;             // throws Error(kUsage)
};

// jump and jerk of every frame f = 0..T-1. Needs kSeamMinFrames frames.
struct FrameMeasures {
  std::vector<double> jump;
  std::vector<double> jerk;
};
FrameMeasures MeasureFrames(const motion::JointPositions& joints, double fps);

// The sources' distribution of the measures (every frame of every source dance, sorted).
class SeamReference {
 public:
  void Add(const FrameMeasures& frames);
  void Finish();  // sorts; call after the last Add
  std::size_t frames() const { return jump_.size(); }
  // numpy.percentile (linear interpolation), p in [0, 100]. Throws Error(kInvalidInput) if empty.
  double JumpPercentile(double p) const;
  double JerkPercentile(double p) const;
  // Share of source frames whose measure is <= value.
  double JumpRank(double value) const;
  double JerkRank(double value) const;

 private:
  std::vector<double> jump_, jerk_;
};

struct JunctionScore {
  int frame = 0;
  bool transition = false;
  double jump = 0, jerk = 0;
  double jump_rank = 0, jerk_rank = 0;  // share of source frames at or below it
};

// Scores of each junction of one dance. Throws Error(kInvalidInput) for a junction outside
// 1..T-1 (naming `what`).
std::vector<JunctionScore> ScoreJunctions(const FrameMeasures& measures,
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
