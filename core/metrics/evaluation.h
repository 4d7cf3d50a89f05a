// The evaluation protocol behind `choreo eval` (docs/eval.md): features of a
// predicted (generated) set and a ground-truth set, then FID_k/FID_g, Dist_k/Dist_g (both sets),
// BeatAlign, PFC and, for stitched dances, the seam metrics. eval/ finds and loads the motions.
//
// Bailando's protocol: both sets get the zero start; the predicted motions' features use their
// first `crop_frames` frames (1200), the ground truth whole sequences; features are z-scored with
// the ground-truth statistics. BeatAlign and PFC use whole sequences.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/metrics/beat_align.h"
#include "core/metrics/fid.h"
#include "core/metrics/geometric_features.h"
#include "core/metrics/kinematic_beats.h"
#include "core/metrics/kinetic_features.h"
#include "core/metrics/pfc.h"
#include "core/metrics/seam_metrics.h"
#include "core/motion/motion.h"
#include "core/progress.h"

namespace choreo::metrics {

// kPublished: bug-compatible with the published AIST++/Bailando code, so numbers compare with
// papers. kCorrected: the kinetic acceleration term fixed; everything else unchanged.
enum class MetricsMode { kPublished, kCorrected };

const char* ToString(MetricsMode mode);                 // "published" / "corrected"
MetricsMode ParseMetricsMode(const std::string& text);  // throws Error(kUsage)
std::string DescribeMode(MetricsMode mode);             // one line, printed with every result

struct EvaluationSettings {
  MetricsMode mode = MetricsMode::kPublished;
  int crop_frames = 1200;  // predicted motions' FID/Dist features: first N frames; 0 = all
  bool zero_start = true;  // subtract frame 0's root (Bailando, both sets)
  double fps = 60.0;       // the rate every motion must have (the metrics are defined at 60 fps)
  GeometricSettings geometric;
  KinematicBeatSettings kinematic_beats;
  BeatAlignSettings beat_align;
  PfcSettings pfc;
  FidSettings fid;
  SeamSettings seams;

  void Validate() const;            // throws Error(kUsage)
  KineticSettings Kinetic() const;  // the kinetic settings the mode implies
};

struct EvaluationMotion {
  std::string name;  // for messages and the report: a file path or a database track name
  double fps = 60.0;
  motion::JointPositions joints;
  std::optional<std::vector<int>> music_beats;     // frames at fps; none: no BeatAlign for it
  std::optional<std::vector<Junction>> junctions;  // none: not a stitched dance
};

// Where Evaluate gets its motions: one at a time, so a large ground truth (AIST++: 1,320
// motions) is never in memory whole. Load must be thread-safe and throw Error naming the motion.
class MotionSource {
 public:
  virtual ~MotionSource() = default;
  virtual int size() const = 0;
  virtual EvaluationMotion Load(int index) const = 0;
};

class InMemoryMotions final : public MotionSource {
 public:
  explicit InMemoryMotions(std::vector<EvaluationMotion> motions) : motions_(std::move(motions)) {}
  int size() const override { return int(motions_.size()); }
  EvaluationMotion Load(int index) const override { return motions_.at(std::size_t(index)); }

 private:
  std::vector<EvaluationMotion> motions_;
};

struct MotionScores {
  std::string name;
  int frames = 0;          // whole sequence
  int feature_frames = 0;  // after the crop
  KineticFeatureVector kinetic{};
  GeometricFeatureVector geometric{};
  int kinematic_beats = 0;
  int music_beats = 0;  // those before frame T-1 (what BeatAlign sees)
  std::optional<double> beat_align;
  double pfc = 0.0;
  std::vector<JunctionScore> junctions;  // predicted stitched dances only
};

struct SetScores {
  std::vector<MotionScores> motions;
  std::optional<double> beat_align;  // mean over the motions that have music beats
  int beat_align_count = 0;
  double pfc = 0.0;  // mean over the motions
};

struct EvaluationReport {
  EvaluationSettings settings;
  SetScores pred, gt;
  std::optional<FidResult> fid_k, fid_g;  // need at least 2 predicted motions
  std::optional<double> dist_k, dist_g;   // of the predicted set; need at least 2
  double dist_k_gt = 0.0, dist_g_gt = 0.0;
  int zero_std_dims_k = 0, zero_std_dims_g = 0;  // constant ground-truth feature dimensions
  std::optional<SeamSummary> seams;              // when a predicted motion has junctions
  std::vector<std::string> notes;                // what the caller should tell the user
};

// Frames a motion needs for every metric at these settings.
int MinimumFrames(const EvaluationSettings& settings);

// Throws Error(kInvalidInput) for an empty predicted set, a ground truth of fewer than 2 motions,
// or a motion that is unusable (wrong frame rate, NaN, too short), naming it; when several
// motions fail, the first in order is reported.
EvaluationReport Evaluate(const MotionSource& pred, const MotionSource& gt,
                          const EvaluationSettings& settings, ProgressSink* progress = nullptr);

}  // namespace choreo::metrics
