#include "core/metrics/seam_metrics.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/metrics/joint_input.h"

namespace choreo::metrics {

void SeamSettings::Validate() const {
  Require(std::isfinite(outlier_percentile) && outlier_percentile > 0 && outlier_percentile <= 100,
          ErrorKind::kUsage,
          "seam metrics: outlier percentile must be in (0, 100], got " +
              std::to_string(outlier_percentile));
}

StepMeasures MeasureSteps(const motion::JointPositions& joints, double fps) {
  Require(std::isfinite(fps) && fps > 0, ErrorKind::kInvalidInput,
          "seam metrics: frame rate must be positive");
  CheckJoints(joints, kSeamMinFrames, "joint positions", "the seam metrics");
  const int frames = joints.frames;
  constexpr int kJ = motion::kJointCount;
  // Largest joint third difference of each stencil t = 2..T-2 (0 elsewhere, never used).
  std::vector<double> third(std::size_t(frames), 0.0);
  for (int t = 2; t + 1 < frames; ++t) {
    const double *a = joints.Frame(t + 1), *b = joints.Frame(t), *c = joints.Frame(t - 1),
                 *d = joints.Frame(t - 2);
    double worst = 0.0;
    for (int j = 0; j < kJ; ++j) {
      double s = 0.0;
      for (int axis = 0; axis < 3; ++axis) {
        const int k = 3 * j + axis;
        const double v = a[k] - 3.0 * b[k] + 3.0 * c[k] - d[k];
        s += v * v;
      }
      worst = std::max(worst, std::sqrt(s));
    }
    third[std::size_t(t)] = worst * fps * fps * fps;
  }
  StepMeasures out;
  out.jump.resize(std::size_t(frames - 1));
  out.jerk.resize(std::size_t(frames - 1));
  for (int f = 1; f < frames; ++f) {
    const double *a = joints.Frame(f), *b = joints.Frame(f - 1);
    double worst = 0.0;
    for (int j = 0; j < kJ; ++j) {
      const double dx = a[3 * j] - b[3 * j], dy = a[3 * j + 1] - b[3 * j + 1],
                   dz = a[3 * j + 2] - b[3 * j + 2];
      worst = std::max(worst, std::sqrt(dx * dx + dy * dy + dz * dz));
    }
    out.jump[std::size_t(f - 1)] = worst;
    double jerk = 0.0;
    for (int t = std::max(2, f - 1); t <= std::min(frames - 2, f + 1); ++t) {
      jerk = std::max(jerk, third[std::size_t(t)]);
    }
    out.jerk[std::size_t(f - 1)] = jerk;
  }
  return out;
}

void SeamReference::Add(const StepMeasures& steps) {
  jump_.insert(jump_.end(), steps.jump.begin(), steps.jump.end());
  jerk_.insert(jerk_.end(), steps.jerk.begin(), steps.jerk.end());
}

void SeamReference::Finish() {
  std::sort(jump_.begin(), jump_.end());
  std::sort(jerk_.begin(), jerk_.end());
}

namespace {

double Percentile(const std::vector<double>& sorted, double p) {
  Require(!sorted.empty(), ErrorKind::kInvalidInput,
          "seam metrics: no source steps to compare with");
  const double position = (double(sorted.size()) - 1.0) * std::clamp(p, 0.0, 100.0) / 100.0;
  const std::size_t below = std::size_t(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double fraction = position - double(below);
  return sorted[below] + (sorted[above] - sorted[below]) * fraction;
}

double Rank(const std::vector<double>& sorted, double value) {
  if (sorted.empty()) return 0.0;
  return double(std::upper_bound(sorted.begin(), sorted.end(), value) - sorted.begin()) /
         double(sorted.size());
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return Percentile(values, 50.0);
}

}  // namespace

double SeamReference::JumpPercentile(double p) const {
  return Percentile(jump_, p);
}
double SeamReference::JerkPercentile(double p) const {
  return Percentile(jerk_, p);
}
double SeamReference::JumpRank(double value) const {
  return Rank(jump_, value);
}
double SeamReference::JerkRank(double value) const {
  return Rank(jerk_, value);
}

std::vector<JunctionScore> ScoreJunctions(const StepMeasures& steps,
                                          const std::vector<Junction>& junctions,
                                          const SeamReference& reference, const std::string& what) {
  std::vector<JunctionScore> scores;
  scores.reserve(junctions.size());
  const int last = int(steps.jump.size());  // frames - 1
  for (const Junction& junction : junctions) {
    Require(junction.frame >= 1 && junction.frame <= last, ErrorKind::kInvalidInput,
            what + ": junction at frame " + std::to_string(junction.frame) +
                " is outside the dance (frames 1.." + std::to_string(last) + ")");
    JunctionScore score;
    score.frame = junction.frame;
    score.transition = junction.transition;
    score.jump = steps.jump[std::size_t(junction.frame - 1)];
    score.jerk = steps.jerk[std::size_t(junction.frame - 1)];
    score.jump_rank = reference.JumpRank(score.jump);
    score.jerk_rank = reference.JerkRank(score.jerk);
    scores.push_back(score);
  }
  return scores;
}

SeamSummary SummarizeSeams(const std::vector<JunctionScore>& scores, const SeamReference& reference,
                           const SeamSettings& settings) {
  settings.Validate();
  SeamSummary out;
  out.outlier_percentile = settings.outlier_percentile;
  out.reference_jump_median = reference.JumpPercentile(50.0);
  out.reference_jerk_median = reference.JerkPercentile(50.0);
  out.reference_jump_outlier = reference.JumpPercentile(settings.outlier_percentile);
  out.reference_jerk_outlier = reference.JerkPercentile(settings.outlier_percentile);
  out.junctions = int(scores.size());
  if (scores.empty()) return out;
  std::vector<double> jumps, jerks;
  int jump_outliers = 0, jerk_outliers = 0;
  for (const JunctionScore& s : scores) {
    out.transitions += s.transition ? 1 : 0;
    jumps.push_back(s.jump);
    jerks.push_back(s.jerk);
    jump_outliers += s.jump > out.reference_jump_outlier ? 1 : 0;
    jerk_outliers += s.jerk > out.reference_jerk_outlier ? 1 : 0;
  }
  const double n = double(scores.size());
  out.transition_share = out.transitions / n;
  out.jump_outlier_share = jump_outliers / n;
  out.jerk_outlier_share = jerk_outliers / n;
  out.jump_max = *std::max_element(jumps.begin(), jumps.end());
  out.jerk_max = *std::max_element(jerks.begin(), jerks.end());
  out.jump_median = Median(std::move(jumps));
  out.jerk_median = Median(std::move(jerks));
  return out;
}

}  // namespace choreo::metrics
