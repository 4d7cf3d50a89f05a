#include "core/metrics/evaluation.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>

#include "core/error.h"
#include "core/metrics/dist.h"
#include "core/metrics/feature_normalization.h"
#include "core/metrics/joint_input.h"

namespace choreo::metrics {

const char* ToString(MetricsMode mode) {
  return mode == MetricsMode::kPublished ? "published" : "corrected";
}

MetricsMode ParseMetricsMode(const std::string& text) {
  if (text == "published") return MetricsMode::kPublished;
  if (text == "corrected") return MetricsMode::kCorrected;
  throw Error(ErrorKind::kUsage, "--mode: expected 'published' or 'corrected', got '" + text + "'");
}

std::string DescribeMode(MetricsMode mode) {
  if (mode == MetricsMode::kPublished) {
    return "published: bug-compatible with AIST++/Bailando (kinetic acceleration with "
           "v1 = p[m] - p[m-1]/dt, Bailando issue 46 / mint issue 62; geometric velocities at "
           "1/120 s; zero start; predicted motions cropped)";
  }
  return "corrected: kinetic acceleration fixed to v1 = (p[m] - p[m-1])/dt, so FID_k and Dist_k "
         "differ from published numbers; everything else as published";
}

void EvaluationSettings::Validate() const {
  Require(crop_frames >= 0, ErrorKind::kUsage,
          "--crop: must be 0 (no crop) or a frame count, got " + std::to_string(crop_frames));
  Require(std::isfinite(fps) && fps > 0, ErrorKind::kUsage, "evaluation fps must be positive");
  Kinetic().Validate();
  geometric.Validate();
  kinematic_beats.Validate();
  beat_align.Validate();
  pfc.Validate();
  seams.Validate();
}

KineticSettings EvaluationSettings::Kinetic() const {
  KineticSettings kinetic;
  kinetic.fps = fps;
  kinetic.acceleration = mode == MetricsMode::kPublished ? AccelerationFormula::kPublished
                                                         : AccelerationFormula::kCorrected;
  return kinetic;
}

int MinimumFrames(const EvaluationSettings& settings) {
  int pfc_step = 1;
  if (settings.pfc.evaluation_fps > 0) {
    pfc_step = std::max(1, int(std::lround(settings.fps / settings.pfc.evaluation_fps)));
  }
  return std::max({kKineticMinFrames, kGeometricMinFrames, kKinematicBeatsMinFrames, kSeamMinFrames,
                   (kPfcMinFrames - 1) * pfc_step + 1});
}

namespace {

struct MotionOutcome {
  MotionScores scores;
  StepMeasures steps;  // ground truth: for the seam reference
};

MotionOutcome ScoreMotion(const EvaluationMotion& m, bool predicted,
                          const EvaluationSettings& settings, const SeamReference* reference) {
  Require(std::abs(m.fps - settings.fps) <= 1e-6, ErrorKind::kInvalidInput,
          m.name + ": motion is at " + std::to_string(m.fps) + " fps; the metrics are defined at " +
              std::to_string(settings.fps) + " fps (resample it, e.g. choreo convert --fps " +
              std::to_string(int(std::lround(settings.fps))) + ")");
  CheckJoints(m.joints, MinimumFrames(settings), m.name,
              "the evaluation (kinetic/geometric features, PFC, seams)");
  MotionOutcome out;
  MotionScores& s = out.scores;
  s.name = m.name;
  s.frames = m.joints.frames;

  motion::JointPositions features = m.joints;
  if (predicted) features = CropFrames(features, settings.crop_frames);
  if (settings.zero_start) features = ZeroStart(features);
  s.feature_frames = features.frames;
  s.kinetic = KineticFeatures(features, settings.Kinetic());
  s.geometric = GeometricFeatures(features, settings.geometric);

  const KinematicBeats beats = DetectKinematicBeats(m.joints, settings.kinematic_beats);
  s.kinematic_beats = int(beats.beats.size());
  if (m.music_beats) {
    const std::vector<int> music = BeatsBefore(*m.music_beats, m.joints.frames - 1);
    s.music_beats = int(music.size());
    const bool over_music = settings.beat_align.direction == BeatAlignDirection::kMusicToDance;
    if (!(over_music ? music : beats.beats).empty()) {
      s.beat_align = BeatAlignScore(music, beats.beats, settings.beat_align);
    }
  }
  s.pfc = PhysicalFootContact(m.joints, m.fps, settings.pfc);

  if (predicted && m.junctions && reference) {
    s.junctions = ScoreJunctions(MeasureSteps(m.joints, m.fps), *m.junctions, *reference, m.name);
  }
  if (!predicted) out.steps = MeasureSteps(m.joints, m.fps);
  return out;
}

// Scores every motion of `source` in parallel; slot i holds motion i, so the result does not
// depend on the thread count. The first failing motion (in order) is rethrown.
std::vector<MotionOutcome> ScoreSet(const MotionSource& source, bool predicted,
                                    const EvaluationSettings& settings,
                                    const SeamReference* reference, ProgressSink& progress,
                                    std::vector<char>* has_junctions) {
  const int n = source.size();
  std::vector<MotionOutcome> outcomes(static_cast<std::size_t>(n));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(n));
  if (has_junctions) has_junctions->assign(static_cast<std::size_t>(n), 0);
  std::atomic<std::size_t> done{0};
  progress.Begin(predicted ? "evaluate predicted motions" : "evaluate ground truth",
                 std::size_t(n));
  tbb::parallel_for(0, n, [&](int i) {
    try {
      const EvaluationMotion m = source.Load(i);
      if (has_junctions) (*has_junctions)[std::size_t(i)] = m.junctions.has_value() ? 1 : 0;
      outcomes[std::size_t(i)] = ScoreMotion(m, predicted, settings, reference);
    } catch (...) {
      errors[std::size_t(i)] = std::current_exception();
    }
    progress.Advance(++done);
  });
  progress.End();
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
  return outcomes;
}

SetScores Summarize(std::vector<MotionOutcome>& outcomes) {
  SetScores set;
  double beat_sum = 0.0, pfc_sum = 0.0;
  for (MotionOutcome& outcome : outcomes) {
    if (outcome.scores.beat_align) {
      beat_sum += *outcome.scores.beat_align;
      ++set.beat_align_count;
    }
    pfc_sum += outcome.scores.pfc;
    set.motions.push_back(std::move(outcome.scores));
  }
  if (set.beat_align_count > 0) set.beat_align = beat_sum / set.beat_align_count;
  if (!set.motions.empty()) set.pfc = pfc_sum / double(set.motions.size());
  return set;
}

template <std::size_t kDim, typename Get>
Eigen::MatrixXd FeatureMatrix(const SetScores& set, Get get) {
  Eigen::MatrixXd out(Eigen::Index(set.motions.size()), Eigen::Index(kDim));
  for (std::size_t i = 0; i < set.motions.size(); ++i) {
    const auto& values = get(set.motions[i]);
    for (std::size_t k = 0; k < kDim; ++k) out(Eigen::Index(i), Eigen::Index(k)) = values[k];
  }
  return out;
}

void NoteBeatAlign(const char* set_name, const SetScores& set, std::vector<std::string>& notes) {
  const int missing = int(set.motions.size()) - set.beat_align_count;
  if (missing == 0) return;
  notes.push_back(std::string("BeatAlign (") + set_name + "): " + std::to_string(missing) + " of " +
                  std::to_string(set.motions.size()) +
                  " motions have no music beats to score, so they are left out");
}

}  // namespace

EvaluationReport Evaluate(const MotionSource& pred, const MotionSource& gt,
                          const EvaluationSettings& settings, ProgressSink* progress) {
  settings.Validate();
  Require(pred.size() >= 1, ErrorKind::kInvalidInput, "the predicted set is empty");
  Require(gt.size() >= 2, ErrorKind::kInvalidInput,
          "the ground-truth set has " + std::to_string(gt.size()) +
              " motion(s); FID and Dist normalise by its mean and spread, which need at least 2");
  NullProgress null_progress;
  ProgressSink& sink = progress ? *progress : null_progress;

  EvaluationReport report;
  report.settings = settings;

  // Ground truth first: its steps are the reference the seams are measured against.
  std::vector<MotionOutcome> gt_outcomes = ScoreSet(gt, false, settings, nullptr, sink, nullptr);
  SeamReference reference;
  for (MotionOutcome& outcome : gt_outcomes) {
    reference.Add(outcome.steps);
    outcome.steps = {};
  }
  reference.Finish();
  std::vector<char> has_junctions;  // not vector<bool>: written from several threads
  std::vector<MotionOutcome> pred_outcomes =
      ScoreSet(pred, true, settings, &reference, sink, &has_junctions);
  report.gt = Summarize(gt_outcomes);
  report.pred = Summarize(pred_outcomes);

  const auto kinetic = [](const MotionScores& s) -> const KineticFeatureVector& {
    return s.kinetic;
  };
  const auto geometric = [](const MotionScores& s) -> const GeometricFeatureVector& {
    return s.geometric;
  };
  const NormalizedFeatures k =
      NormalizeByGroundTruth(FeatureMatrix<kKineticFeatureDim>(report.gt, kinetic),
                             FeatureMatrix<kKineticFeatureDim>(report.pred, kinetic));
  const NormalizedFeatures g =
      NormalizeByGroundTruth(FeatureMatrix<kGeometricFeatureDim>(report.gt, geometric),
                             FeatureMatrix<kGeometricFeatureDim>(report.pred, geometric));
  report.zero_std_dims_k = k.zero_std_dims;
  report.zero_std_dims_g = g.zero_std_dims;
  report.dist_k_gt = AveragePairwiseDistance(k.gt);
  report.dist_g_gt = AveragePairwiseDistance(g.gt);
  if (pred.size() >= 2) {
    report.fid_k = FrechetDistance(k.pred, k.gt, settings.fid);
    report.fid_g = FrechetDistance(g.pred, g.gt, settings.fid);
    report.dist_k = AveragePairwiseDistance(k.pred);
    report.dist_g = AveragePairwiseDistance(g.pred);
  } else {
    report.notes.push_back(
        "FID and Dist need at least 2 predicted motions; only BeatAlign, PFC and seams are given");
  }
  for (const auto& [dims, name] :
       {std::pair{k.zero_std_dims, "kinetic"}, std::pair{g.zero_std_dims, "geometric"}}) {
    if (dims > 0) {
      report.notes.push_back(std::to_string(dims) + " " + name +
                             " feature dimension(s) are constant over the ground truth; as in "
                             "Bailando they are divided by 1e-10, which can dominate FID");
    }
  }
  for (const auto& note : {std::pair{report.fid_k, "FID_k"}, std::pair{report.fid_g, "FID_g"}}) {
    if (note.first && note.first->retried) {
      report.notes.push_back(std::string(note.second) +
                             ": the product of the covariances was not finite; retried with " +
                             std::to_string(note.first->offset_used) + " added to the diagonals");
    }
  }
  NoteBeatAlign("predicted", report.pred, report.notes);
  NoteBeatAlign("ground truth", report.gt, report.notes);

  if (std::find(has_junctions.begin(), has_junctions.end(), 1) != has_junctions.end()) {
    std::vector<JunctionScore> pool;
    for (const MotionScores& s : report.pred.motions) {
      pool.insert(pool.end(), s.junctions.begin(), s.junctions.end());
    }
    report.seams = SummarizeSeams(pool, reference, settings.seams);
  }
  return report;
}

}  // namespace choreo::metrics
