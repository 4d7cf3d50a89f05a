#include "synth/realism.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/metrics/pfc.h"
#include "core/motion/forward_kinematics.h"
#include "storage/aist_layout.h"
#include "storage/motion_io.h"
#include "synth/dance_synthesizer.h"
#include "synth/music_synthesizer.h"

namespace choreo::synth {
namespace {

namespace fs = std::filesystem;
using metrics::JointGroup;

struct Clip {
  motion::JointPositions joints;
  double fps = 60.0;
  std::string style;  // "gBR_sBM" from the AIST++ name; "" when it is not one
};

std::string StyleLabel(const std::string& sequence_name) {
  const auto style = storage::aist::SequenceStyleOf(sequence_name);
  return style ? style->genre + "_" + style->situation : "";
}

RealismSide Measure(const std::vector<const Clip*>& clips) {
  RealismSide side;
  std::vector<double> pfc(clips.size());
  std::vector<metrics::KineticFeatureVector> kinetic(clips.size());
  std::vector<metrics::GeometricFeatureVector> geometric(clips.size());
  tbb::parallel_for(std::size_t{0}, clips.size(), [&](std::size_t i) {
    metrics::KineticSettings k;
    k.fps = clips[i]->fps;
    k.acceleration = metrics::AccelerationFormula::kCorrected;
    pfc[i] = metrics::PhysicalFootContact(clips[i]->joints, clips[i]->fps);
    kinetic[i] = metrics::KineticFeatures(clips[i]->joints, k);
    geometric[i] = metrics::GeometricFeatures(clips[i]->joints);
  });
  metrics::MotionStatisticsAccumulator statistics;
  for (std::size_t i = 0; i < clips.size(); ++i) {  // in order: the sums do not depend on -j
    statistics.Add(clips[i]->joints, clips[i]->fps);
    side.pfc += pfc[i] / clips.size();
    for (int d = 0; d < metrics::kKineticFeatureDim; ++d)
      side.kinetic[d] += kinetic[i][d] / clips.size();
    for (int d = 0; d < metrics::kGeometricFeatureDim; ++d)
      side.geometric[d] += geometric[i][d] / clips.size();
  }
  side.statistics = statistics.Summary();
  return side;
}

std::vector<const Clip*> Select(const std::vector<Clip>& clips,
                                const std::function<bool(const Clip&)>& keep) {
  std::vector<const Clip*> selected;
  for (const Clip& clip : clips)
    if (keep(clip)) selected.push_back(&clip);
  return selected;
}

// The plan's dances `dances`, each to its song's true beats (every song rendered once).
std::vector<Clip> SyntheticClips(const CorpusPlan& plan, const std::vector<std::size_t>& dances) {
  std::vector<int> songs;
  for (std::size_t d : dances) songs.push_back(plan.dances[d].song);
  std::sort(songs.begin(), songs.end());
  songs.erase(std::unique(songs.begin(), songs.end()), songs.end());
  std::vector<Song> rendered(songs.size());
  tbb::parallel_for(std::size_t{0}, songs.size(), [&](std::size_t i) {
    rendered[i] = SynthesizeSong(plan.songs[std::size_t(songs[i])].spec);
  });
  std::vector<Clip> clips(dances.size());
  tbb::parallel_for(std::size_t{0}, dances.size(), [&](std::size_t i) {
    const DancePlan& dance_plan = plan.dances[dances[i]];
    const auto at = std::lower_bound(songs.begin(), songs.end(), dance_plan.song);
    const Song& song = rendered[std::size_t(at - songs.begin())];
    const DanceSpec spec = PlannedDanceSpec(plan, dance_plan, song.beat_times, song.beats_per_bar);
    const Dance dance = SynthesizeDance(spec);
    clips[i].joints = motion::ForwardKinematics(dance.motion);
    clips[i].fps = dance.motion.fps;
    clips[i].style = StyleLabel(dance_plan.name);
  });
  return clips;
}

// The pooled sample: song i's dance i mod dances-per-song, so sBM and sFM alternate.
std::vector<std::size_t> PooledDances(const CorpusPlan& plan) {
  const std::size_t per_song = std::size_t(plan.settings.dances_per_song);
  std::vector<std::size_t> dances;
  for (std::size_t i = 0; i < plan.songs.size(); ++i) dances.push_back(i * per_song + i % per_song);
  return dances;
}

std::vector<Clip> RealClips(const std::string& folder) {
  Require(fs::is_directory(folder), ErrorKind::kNotFound,
          "realism: real motion folder " + folder + " does not exist");
  std::vector<std::string> paths;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file() && storage::IsMotionFile(entry.path().string()))
      paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  Require(!paths.empty(), ErrorKind::kNotFound,
          "realism: no motion file (.pkl, .npz, .bvh, .h5) in " + folder);
  std::vector<Clip> clips(paths.size());
  tbb::parallel_for(std::size_t{0}, paths.size(), [&](std::size_t i) {
    const motion::Motion m = storage::ReadMotion(paths[i]);
    clips[i].joints = motion::ForwardKinematics(m);
    clips[i].fps = m.fps;
    clips[i].style = StyleLabel(fs::path(paths[i]).stem().string());
  });
  return clips;
}

// Frames of the real clips per genre x situation (map order: the report's order).
std::map<std::string, double> RealFrames(const std::vector<Clip>& real) {
  std::map<std::string, double> frames;
  for (const Clip& clip : real)
    if (!clip.style.empty()) frames[clip.style] += double(clip.joints.frames);
  return frames;
}

// For each real genre x situation, as many of the plan's dances of that genre and situation as
// give it its real share of `total` (synthetic dances are all as long), spread evenly over
// the plan's songs and dancers.
std::vector<std::size_t> MatchedDances(const CorpusPlan& plan,
                                       const std::map<std::string, double>& real_frames,
                                       int total) {
  double all = 0.0;
  for (const auto& entry : real_frames) all += entry.second;
  std::vector<std::size_t> dances;
  for (const auto& [style, frames] : real_frames) {
    std::vector<std::size_t> candidates;
    for (std::size_t d = 0; d < plan.dances.size(); ++d)
      if (StyleLabel(plan.dances[d].name) == style) candidates.push_back(d);
    const std::size_t n =
        std::min(candidates.size(), std::size_t(std::max(1L, std::lround(total * frames / all))));
    for (std::size_t k = 0; k < n; ++k)
      dances.push_back(candidates[(2 * k + 1) * candidates.size() / (2 * n)]);
  }
  return dances;
}

// Whether `clip` belongs to the group `label`: its genre x situation, or its genre.
bool InGroup(const Clip& clip, const std::string& label) {
  return clip.style == label || (label.size() == 3 && clip.style.rfind(label + "_", 0) == 0);
}

RealismGroup MeasureGroup(const std::string& label, const std::vector<const Clip*>& synthetic,
                          const std::vector<const Clip*>& real) {
  // One side's statistics of the group, its clip count and its share of the side's frames.
  const auto side = [&](const std::vector<const Clip*>& clips, metrics::MotionStatistics* stats,
                        int* count, double* share) {
    metrics::MotionStatisticsAccumulator accumulator;
    double frames = 0.0, all = 0.0;
    for (const Clip* clip : clips) {
      all += clip->joints.frames;
      if (!InGroup(*clip, label)) continue;
      accumulator.Add(clip->joints, clip->fps), frames += clip->joints.frames, ++*count;
    }
    *stats = accumulator.Summary();
    *share = all > 0.0 ? frames / all : 0.0;
  };
  RealismGroup group;
  group.label = label;
  side(synthetic, &group.synthetic, &group.synthetic_clips, &group.synthetic_share);
  side(real, &group.real, &group.real_clips, &group.real_share);
  return group;
}

// The genre x situation groups of the real folder, then each genre found in several situations.
std::vector<std::string> GroupLabels(const std::map<std::string, double>& real_frames) {
  std::vector<std::string> labels;
  std::map<std::string, int> situations;
  for (const auto& entry : real_frames) {
    labels.push_back(entry.first);
    ++situations[entry.first.substr(0, 3)];
  }
  for (const auto& [genre, count] : situations)
    if (count > 1) labels.push_back(genre);
  return labels;
}

double Mean(const double* v, int n, int stride) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += v[i * stride];
  return sum / n;
}

double Ratio(double x, double y) {
  return y != 0.0 ? x / y : 0.0;
}

void PrintRow(std::FILE* out, const char* what, double synthetic, double real, const char* unit) {
  std::fprintf(out, "%-34s %10.3f %10.3f %8.2f  %s\n", what, synthetic, real,
               Ratio(synthetic, real), unit);
}

bool Within(double synthetic, double real, double tolerance) {
  return real > 0.0 && std::abs(synthetic / real - 1.0) <= tolerance;
}

void PrintTargets(const RealismTargets& t, std::FILE* out) {
  std::fprintf(out,
               "targets: %d of %d speeds within range (mean, p50 +-25%%, p99 +-30%%); floor travel "
               "%s, pelvis height deviation %s (+-30%%); PFC %s\n",
               t.speeds_met, t.speeds, t.travel ? "met" : "missed", t.height ? "met" : "missed",
               t.pfc ? "met" : "missed");
}

void PrintComparison(const RealismSide& synthetic, const RealismSide& real, std::FILE* out,
                     bool brief) {
  const metrics::MotionStatistics& s = synthetic.statistics;
  const metrics::MotionStatistics& r = real.statistics;
  std::fprintf(out, "%-16s %-22s %-22s %s\n", "joint speed, m/s", "synthetic mean/p50/p99",
               "real mean/p50/p99", "ratio mean/p50/p99");
  for (int g = 0; g < metrics::kJointGroupCount; ++g) {
    const metrics::SpeedDistribution& a = s.speed[g];
    const metrics::SpeedDistribution& b = r.speed[g];
    std::fprintf(out, "%-16s %6.2f %6.2f %6.2f    %6.2f %6.2f %6.2f    %5.2f %5.2f %5.2f\n",
                 std::string(metrics::JointGroupName(static_cast<JointGroup>(g))).c_str(), a.mean,
                 a.p50, a.p99, b.mean, b.p50, b.p99, Ratio(a.mean, b.mean), Ratio(a.p50, b.p50),
                 Ratio(a.p99, b.p99));
  }
  std::fprintf(out, "\n%-34s %10s %10s %8s\n", "", "synthetic", "real", "ratio");
  PrintRow(out, "floor travel of the pelvis", s.floor_travel, r.floor_travel, "m/s");
  PrintRow(out, "pelvis height, standard deviation", s.pelvis_height_std, r.pelvis_height_std, "m");
  PrintRow(out, "foot-contact share", s.foot_contact_share, r.foot_contact_share, "of foot-frames");
  PrintRow(out, "PFC (EDGE, lower is better)", synthetic.pfc, real.pfc, "");
  PrintTargets(JudgeRealism(synthetic, real), out);
  const double* ks = synthetic.kinetic.data();
  const double* kr = real.kinetic.data();
  const int joints = metrics::kKineticFeatureDim / 3;
  PrintRow(out, "kinetic KE_h, mean of joints", Mean(ks, joints, 3), Mean(kr, joints, 3),
           "m^2/s^2");
  PrintRow(out, "kinetic KE_v, mean of joints", Mean(ks + 1, joints, 3), Mean(kr + 1, joints, 3),
           "m^2/s^2");
  PrintRow(out, "kinetic EE, mean of joints", Mean(ks + 2, joints, 3), Mean(kr + 2, joints, 3),
           "m/s^2 (corrected)");
  PrintRow(out, "geometric firing rate, mean of 32", Mean(synthetic.geometric.data(), 32, 1),
           Mean(real.geometric.data(), 32, 1), "");
  if (brief) return;
  std::fprintf(out, "geometric features 0-31, synthetic / real:\n");
  for (int row = 0; row < 4; ++row) {
    for (const RealismSide* side : {&synthetic, &real}) {
      std::fprintf(out, "  %s %2d-%2d", side == &synthetic ? "syn " : "real", 8 * row, 8 * row + 7);
      for (int d = 8 * row; d < 8 * row + 8; ++d) std::fprintf(out, " %5.2f", side->geometric[d]);
      std::fprintf(out, "\n");
    }
  }
}

void PrintTitle(const char* title, const RealismSide& synthetic, const RealismSide& real,
                std::FILE* out) {
  const metrics::MotionStatistics& s = synthetic.statistics;
  const metrics::MotionStatistics& r = real.statistics;
  std::fprintf(out, "%s: %d synthetic dances (%.0f s) against %d real sequences (%.0f s)\n\n",
               title, s.clips, s.seconds, r.clips, r.seconds);
}

// Per genre x situation (and genre): its share of the frames and the figures that differ most
// between genres, synthetic against real.
void PrintGroups(const std::vector<RealismGroup>& groups, std::FILE* out) {
  std::fprintf(out, "\n%-8s %-9s %-11s %-28s %-13s %-13s %s\n", "group", "clips s/r", "frames s/r",
               "feet mean/p50/p99 syn | real", "pelvis sd s/r", "travel s/r", "contact s/r");
  for (const RealismGroup& g : groups) {
    const metrics::SpeedDistribution& a = g.synthetic.speed[int(JointGroup::kFeet)];
    const metrics::SpeedDistribution& b = g.real.speed[int(JointGroup::kFeet)];
    std::fprintf(out,
                 "%-8s %3d %3d   %4.2f %4.2f   %4.2f %4.2f %5.2f | %4.2f %4.2f %5.2f  %5.3f %5.3f  "
                 "%5.2f %5.2f  %5.2f %5.2f\n",
                 g.label.c_str(), g.synthetic_clips, g.real_clips, g.synthetic_share, g.real_share,
                 a.mean, a.p50, a.p99, b.mean, b.p50, b.p99, g.synthetic.pelvis_height_std,
                 g.real.pelvis_height_std, g.synthetic.floor_travel, g.real.floor_travel,
                 g.synthetic.foot_contact_share, g.real.foot_contact_share);
  }
}

}  // namespace

RealismTargets JudgeRealism(const RealismSide& synthetic, const RealismSide& real) {
  RealismTargets t;
  for (int g = 0; g < metrics::kJointGroupCount; ++g) {
    const metrics::SpeedDistribution& a = synthetic.statistics.speed[g];
    const metrics::SpeedDistribution& b = real.statistics.speed[g];
    t.speeds_met +=
        Within(a.mean, b.mean, 0.25) + Within(a.p50, b.p50, 0.25) + Within(a.p99, b.p99, 0.30);
    t.speeds += 3;
  }
  t.travel = Within(synthetic.statistics.floor_travel, real.statistics.floor_travel, 0.30);
  t.height =
      Within(synthetic.statistics.pelvis_height_std, real.statistics.pelvis_height_std, 0.30);
  t.pfc = synthetic.pfc <= real.pfc;
  return t;
}

RealismReport MeasureRealism(const RealismSettings& settings) {
  RealismReport report;
  const CorpusPlan plan = PlanCorpus(settings.plan);
  const std::vector<Clip> real = RealClips(settings.real_folder);
  const std::vector<Clip> pooled = SyntheticClips(plan, PooledDances(plan));
  const auto all = [](const Clip&) { return true; };
  report.real = Measure(Select(real, all));
  report.synthetic = Measure(Select(pooled, all));

  const std::map<std::string, double> real_frames = RealFrames(real);
  const std::vector<Clip> matched =
      SyntheticClips(plan, MatchedDances(plan, real_frames, int(plan.songs.size())));
  const auto named = [](const Clip& clip) { return !clip.style.empty(); };
  const std::vector<const Clip*> matched_real = Select(real, named);
  const std::vector<const Clip*> matched_synthetic = Select(matched, all);
  report.unnamed_real = int(real.size() - matched_real.size());
  if (matched_real.empty() || matched_synthetic.empty()) return report;
  report.matched_real = Measure(matched_real);
  report.matched_synthetic = Measure(matched_synthetic);
  for (const std::string& label : GroupLabels(real_frames))
    report.groups.push_back(MeasureGroup(label, matched_synthetic, matched_real));
  return report;
}

void PrintRealismReport(const RealismReport& report, std::FILE* out, bool brief) {
  std::fprintf(out,
               "realism: the targets (docs/synth.md, \"Realism\") are judged on the style-matched "
               "tables (synthetic "
               "dances of the real folder's genre x situation mix)\n\n");
  if (report.groups.empty()) {
    std::fprintf(out,
                 "style-matched: none (no real file has an AIST++ name whose genre and "
                 "situation the synthetic corpus has)\n");
  } else {
    PrintTitle("STYLE-MATCHED", report.matched_synthetic, report.matched_real, out);
    if (report.unnamed_real > 0)
      std::fprintf(out, "(%d real files without an AIST++ name left out)\n\n", report.unnamed_real);
    PrintComparison(report.matched_synthetic, report.matched_real, out, brief);
    PrintGroups(report.groups, out);
  }
  std::fprintf(out, "\n");
  PrintTitle("POOLED (all ten styles)", report.synthetic, report.real, out);
  PrintComparison(report.synthetic, report.real, out, brief);
}

std::string RealMotionFolder(const std::string& shared) {
  return shared + "/data/motions/aistpp";
}

void PrintRealismSection(const std::string& real_folder, bool quick, std::FILE* out) {
  RealismSettings settings;
  settings.real_folder = real_folder;
  if (quick) settings.plan.songs = 20;
  std::fprintf(out, "\n");
  if (!fs::is_directory(settings.real_folder)) {
    std::fprintf(out, "realism: skipped, no real motions in %s (set CHOREO_SHARED)\n",
                 settings.real_folder.c_str());
    return;
  }
  PrintRealismReport(MeasureRealism(settings), out, true);
}

}  // namespace choreo::synth
