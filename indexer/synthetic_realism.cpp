#include "indexer/synthetic_realism.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/metrics/pfc.h"
#include "core/motion/forward_kinematics.h"
#include "core/synth/dance_synthesizer.h"
#include "core/synth/music_synthesizer.h"
#include "storage/motion_io.h"

namespace choreo::indexer {
namespace {

namespace fs = std::filesystem;
using metrics::JointGroup;

struct Clip {
  motion::JointPositions joints;
  double fps = 60.0;
};

RealismSide Measure(const std::vector<Clip>& clips) {
  RealismSide side;
  std::vector<double> pfc(clips.size());
  std::vector<metrics::KineticFeatureVector> kinetic(clips.size());
  std::vector<metrics::GeometricFeatureVector> geometric(clips.size());
  tbb::parallel_for(std::size_t{0}, clips.size(), [&](std::size_t i) {
    metrics::KineticSettings k;
    k.fps = clips[i].fps;
    k.acceleration = metrics::AccelerationFormula::kCorrected;
    pfc[i] = metrics::PhysicalFootContact(clips[i].joints, clips[i].fps);
    kinetic[i] = metrics::KineticFeatures(clips[i].joints, k);
    geometric[i] = metrics::GeometricFeatures(clips[i].joints);
  });
  metrics::MotionStatisticsAccumulator statistics;
  for (std::size_t i = 0; i < clips.size(); ++i) {  // in order: the sums do not depend on -j
    statistics.Add(clips[i].joints, clips[i].fps);
    side.pfc += pfc[i] / clips.size();
    for (int d = 0; d < metrics::kKineticFeatureDim; ++d)
      side.kinetic[d] += kinetic[i][d] / clips.size();
    for (int d = 0; d < metrics::kGeometricFeatureDim; ++d)
      side.geometric[d] += geometric[i][d] / clips.size();
  }
  side.statistics = statistics.Summary();
  return side;
}

std::vector<Clip> SyntheticClips(const synth::CorpusPlanSettings& settings) {
  const synth::CorpusPlan plan = synth::PlanCorpus(settings);
  std::vector<Clip> clips(plan.songs.size());
  tbb::parallel_for(std::size_t{0}, plan.songs.size(), [&](std::size_t i) {
    const synth::SongPlan& song_plan = plan.songs[i];
    const synth::Song song = synth::SynthesizeSong(song_plan.spec);
    const std::size_t j = i % std::size_t(settings.dances_per_song);
    const synth::DancePlan& dance_plan = plan.dances[i * std::size_t(settings.dances_per_song) + j];
    synth::DanceSpec spec;
    spec.style = song_plan.style;
    spec.beat_times = song.beat_times;
    spec.beats_per_bar = song.beats_per_bar;
    spec.seconds = song_plan.spec.seconds;
    spec.basic = dance_plan.basic;
    spec.dancer = dance_plan.dancer;
    spec.seed = dance_plan.seed;
    const synth::Dance dance = synth::SynthesizeDance(spec);
    clips[i].joints = motion::ForwardKinematics(dance.motion);
    clips[i].fps = dance.motion.fps;
  });
  return clips;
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
  });
  return clips;
}

double Mean(const double* v, int n, int stride) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += v[i * stride];
  return sum / n;
}

void PrintRow(std::FILE* out, const char* what, double synthetic, double real, const char* unit) {
  const double ratio = real != 0.0 ? synthetic / real : 0.0;
  std::fprintf(out, "%-34s %10.3f %10.3f %8.2f  %s\n", what, synthetic, real, ratio, unit);
}

}  // namespace

RealismReport MeasureRealism(const RealismSettings& settings) {
  RealismReport report;
  report.real = Measure(RealClips(settings.real_folder));
  report.synthetic = Measure(SyntheticClips(settings.plan));
  return report;
}

void PrintRealismReport(const RealismReport& report, std::FILE* out, bool brief) {
  const metrics::MotionStatistics& s = report.synthetic.statistics;
  const metrics::MotionStatistics& r = report.real.statistics;
  std::fprintf(out, "realism: %d synthetic dances (%.0f s) against %d real sequences (%.0f s)\n\n",
               s.clips, s.seconds, r.clips, r.seconds);
  std::fprintf(out, "%-16s %-22s %-22s %s\n", "joint speed, m/s", "synthetic mean/p50/p99",
               "real mean/p50/p99", "ratio mean/p50/p99");
  for (int g = 0; g < metrics::kJointGroupCount; ++g) {
    const metrics::SpeedDistribution& a = s.speed[g];
    const metrics::SpeedDistribution& b = r.speed[g];
    const auto ratio = [](double x, double y) { return y != 0.0 ? x / y : 0.0; };
    std::fprintf(out, "%-16s %6.2f %6.2f %6.2f    %6.2f %6.2f %6.2f    %5.2f %5.2f %5.2f\n",
                 std::string(metrics::JointGroupName(static_cast<JointGroup>(g))).c_str(), a.mean,
                 a.p50, a.p99, b.mean, b.p50, b.p99, ratio(a.mean, b.mean), ratio(a.p50, b.p50),
                 ratio(a.p99, b.p99));
  }
  std::fprintf(out, "\n%-34s %10s %10s %8s\n", "", "synthetic", "real", "ratio");
  PrintRow(out, "floor travel of the pelvis", s.floor_travel, r.floor_travel, "m/s");
  PrintRow(out, "pelvis height, standard deviation", s.pelvis_height_std, r.pelvis_height_std, "m");
  PrintRow(out, "foot-contact share", s.foot_contact_share, r.foot_contact_share, "of foot-frames");
  PrintRow(out, "PFC (EDGE, lower is better)", report.synthetic.pfc, report.real.pfc, "");
  const double* ks = report.synthetic.kinetic.data();
  const double* kr = report.real.kinetic.data();
  const int joints = metrics::kKineticFeatureDim / 3;
  PrintRow(out, "kinetic KE_h, mean of joints", Mean(ks, joints, 3), Mean(kr, joints, 3),
           "m^2/s^2");
  PrintRow(out, "kinetic KE_v, mean of joints", Mean(ks + 1, joints, 3), Mean(kr + 1, joints, 3),
           "m^2/s^2");
  PrintRow(out, "kinetic EE, mean of joints", Mean(ks + 2, joints, 3), Mean(kr + 2, joints, 3),
           "m/s^2 (corrected)");
  PrintRow(out, "geometric firing rate, mean of 32", Mean(report.synthetic.geometric.data(), 32, 1),
           Mean(report.real.geometric.data(), 32, 1), "");
  if (brief) return;
  std::fprintf(out, "geometric features 0-31, synthetic / real:\n");
  for (int row = 0; row < 4; ++row) {
    for (const RealismSide* side : {&report.synthetic, &report.real}) {
      std::fprintf(out, "  %s %2d-%2d", side == &report.synthetic ? "syn " : "real", 8 * row,
                   8 * row + 7);
      for (int d = 8 * row; d < 8 * row + 8; ++d) std::fprintf(out, " %5.2f", side->geometric[d]);
      std::fprintf(out, "\n");
    }
  }
}

std::string DefaultRealMotionFolder(const std::string& shared_root) {
  const char* shared = std::getenv("CHOREO_SHARED");
  return (shared != nullptr && *shared != '\0' ? std::string(shared) : shared_root) +
         "/data/motions/aistpp";
}

void PrintRealismSection(bool quick, std::FILE* out) {
  RealismSettings settings;
  settings.real_folder = DefaultRealMotionFolder();
  if (quick) settings.plan.songs = 20;
  std::fprintf(out, "\n");
  if (!fs::is_directory(settings.real_folder)) {
    std::fprintf(out, "realism: skipped, no real motions in %s (set CHOREO_SHARED)\n",
                 settings.real_folder.c_str());
    return;
  }
  PrintRealismReport(MeasureRealism(settings), out, true);
}

}  // namespace choreo::indexer
