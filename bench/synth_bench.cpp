// How fast `choreo synth` makes an AIST++-sized corpus (60 songs x 23 dances x 20 s by default):
// music rendering and dance synthesis in memory, each at 1 thread (the baseline) and at every
// thread, then the whole corpus written to disk. Prints medians of several runs.
// --realism instead prints how the synthetic dances move next to real motion capture
// (synth/realism.h; the corpus: 60 x 23 x 13 s, seed 7).
//
//   bench_synth [--help] [--runs 3] [--songs 60] [--dances-per-song 23] [--seconds 20] [--seed 1]
//               [--dir /tmp/x]
//   bench_synth --realism [--real DIR] [--songs 60] [--dances-per-song 23] [--seconds 13]
//               [--seed 7]    (DIR: default $CHOREO_SHARED or ../shared, data/motions/aistpp)
//   bench_synth --joint-limits [--songs 60] [--dances-per-song 23] [--seconds 13] [--seed 7]
//               (FindJointLimitViolations on every dance of the plan)
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "bench/quality/shared_folder.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "synth/corpus_plan.h"
#include "synth/corpus_writer.h"
#include "synth/dance_style.h"
#include "synth/dance_synthesizer.h"
#include "synth/joint_limits.h"
#include "synth/music_synthesizer.h"
#include "synth/realism.h"

namespace {

using namespace choreo;

struct Timing {
  double wall = 0.0, cpu = 0.0;
};

Timing Measure(const std::function<void()>& work) {
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  work();
  Timing t;
  t.cpu = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  t.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return t;
}

Timing Median(std::vector<Timing> runs) {
  std::sort(runs.begin(), runs.end(),
            [](const Timing& a, const Timing& b) { return a.wall < b.wall; });
  return runs[runs.size() / 2];
}

// The move a dance's frame is in, after the one before it: "toprock after six_step".
std::string MoveAt(const synth::Dance& dance, const synth::DanceSpec& spec, int frame) {
  const double beat = synth::BeatPosition(spec.beat_times, frame / dance.motion.fps);
  std::string_view before = "-", now = "-";
  for (const synth::PlacedMove& m : dance.moves) {
    if (m.start_beat > beat) break;
    before = now, now = m.name;
  }
  return std::string(now) + " after " + std::string(before);
}

// How many of the plan's dances leave a human joint limit, and in how many joint-frames: the
// whole corpus, not only the tests' dances.
void PrintJointLimits(const synth::CorpusPlanSettings& settings) {
  const synth::CorpusPlan plan = synth::PlanCorpus(settings);
  std::vector<synth::Song> songs(plan.songs.size());
  tbb::parallel_for(std::size_t{0}, plan.songs.size(),
                    [&](std::size_t i) { songs[i] = synth::SynthesizeSong(plan.songs[i].spec); });
  std::vector<std::size_t> counts(plan.dances.size(), 0), frames(plan.dances.size(), 0);
  std::vector<double> worst(plan.dances.size(), 0.0);
  std::vector<std::vector<std::string>> kinds(plan.dances.size());
  tbb::parallel_for(std::size_t{0}, plan.dances.size(), [&](std::size_t i) {
    const synth::DancePlan& d = plan.dances[i];
    const synth::Song& song = songs[std::size_t(d.song)];
    const synth::DanceSpec spec =
        synth::PlannedDanceSpec(plan, d, song.beat_times, song.beats_per_bar);
    const synth::Dance dance = synth::SynthesizeDance(spec);
    const auto violations = synth::FindJointLimitViolations(dance.motion, {}, 1u << 30);
    counts[i] = violations.size();
    frames[i] = std::size_t(dance.motion.FrameCount());
    for (const auto& v : violations) {
      worst[i] = std::max(worst[i], v.value_deg - v.limit_deg);
      kinds[i].push_back(std::string(motion::JointNames()[std::size_t(v.joint)]) + " " + v.measure +
                         " in " + MoveAt(dance, spec, v.frame));
    }
  });
  std::size_t dances = 0, bad = 0, joint_frames = 0, all = 0;
  double beyond = 0.0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    ++dances, all += frames[i], joint_frames += counts[i];
    bad += counts[i] > 0, beyond = std::max(beyond, worst[i]);
  }
  std::printf(
      "joint limits: %zu of %zu dances leave one, %zu joint-frames in %zu "
      "frames, up to %.1f deg beyond\n",
      bad, dances, joint_frames, all, beyond);
  std::map<std::string, std::size_t> by_kind;  // (sorted: the same order at any thread count)
  for (const auto& list : kinds)
    for (const std::string& kind : list) ++by_kind[kind];
  for (const auto& [kind, n] : by_kind) std::printf("  %-28s %6zu joint-frames\n", kind.c_str(), n);
}

constexpr const char* kUsage =
    "usage: bench_synth [--runs N] [--songs N] [--dances-per-song N] [--seconds S] [--seed K]\n"
    "                   [--dir DIR]\n"
    "       bench_synth --realism [--real DIR] [--songs N] [--dances-per-song N] [--seconds S]\n"
    "                   [--seed K]\n"
    "       bench_synth --joint-limits [--songs N] [--dances-per-song N] [--seconds S]\n"
    "                   [--seed K]\n";

struct Options {
  enum class Mode { kThroughput, kRealism, kJointLimits } mode = Mode::kThroughput;
  int runs = 3;
  bool seed_given = false;
  synth::CorpusPlanSettings plan;
  synth::RealismSettings realism;
  std::string dir = (std::filesystem::temp_directory_path() / "choreo-bench-synth").string();
};

enum class Parsed { kRun, kHelp, kBad };

// The options of the command line; kBad (after saying why) for an unknown or incomplete one.
Parsed ParseOptions(int argc, char** argv, Options* o) {
  o->realism.real_folder = synth::RealMotionFolder(bench::SharedFolder());
  o->plan.songs = 60;
  o->plan.dances_per_song = 23;
  o->plan.seconds = 0.0;  // 20 s, or the realism plan's 13 s for --realism and --joint-limits
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--realism" || flag == "--joint-limits") {
      o->mode = flag == "--realism" ? Options::Mode::kRealism : Options::Mode::kJointLimits;
      continue;
    }
    const bool valued = flag == "--runs" || flag == "--songs" || flag == "--dances-per-song" ||
                        flag == "--seconds" || flag == "--seed" || flag == "--dir" ||
                        flag == "--real";
    if (flag == "--help" || flag == "-h") return Parsed::kHelp;
    if (!valued || i + 1 >= argc) {
      std::fprintf(stderr, "bench_synth: %s %s\n", valued ? "no value after" : "unknown option",
                   flag.c_str());
      return Parsed::kBad;
    }
    const char* value = argv[++i];
    if (flag == "--runs") o->runs = std::max(1, std::atoi(value));
    if (flag == "--songs") o->plan.songs = std::atoi(value);
    if (flag == "--dances-per-song") o->plan.dances_per_song = std::atoi(value);
    if (flag == "--seconds") o->plan.seconds = std::atof(value);
    if (flag == "--seed") o->plan.seed = std::strtoull(value, nullptr, 10), o->seed_given = true;
    if (flag == "--dir") o->dir = value;
    if (flag == "--real") o->realism.real_folder = value;
  }
  if (o->mode != Options::Mode::kThroughput) {
    if (o->plan.seconds <= 0.0) o->plan.seconds = o->realism.plan.seconds;
    if (!o->seed_given) o->plan.seed = o->realism.plan.seed;
  }
  return Parsed::kRun;
}

// The throughput table: music and dances in memory at 1 thread and at all, then the whole
// corpus written to disk.
void PrintThroughput(synth::CorpusPlanSettings settings, int runs, const std::string& dir) {
  if (settings.seconds <= 0.0) settings.seconds = 20.0;
  const synth::CorpusPlan plan = synth::PlanCorpus(settings);
  const int all = HardwareThreads();
  const double motion_seconds = plan.dances.size() * settings.seconds;
  const double music_seconds = plan.songs.size() * settings.seconds;
  std::printf(
      "synthetic corpus: %zu songs x %d dances x %.0f s (%.0f min of motion), %d runs, %d hardware "
      "threads\n\n",
      plan.songs.size(), settings.dances_per_song, settings.seconds, motion_seconds / 60, runs,
      all);

  // The beats every dance needs, rendered once.
  std::vector<synth::Song> songs(plan.songs.size());
  auto render_music = [&] {
    tbb::parallel_for(std::size_t{0}, plan.songs.size(),
                      [&](std::size_t i) { songs[i] = synth::SynthesizeSong(plan.songs[i].spec); });
  };
  auto make_dances = [&] {
    tbb::parallel_for(std::size_t{0}, plan.dances.size(), [&](std::size_t i) {
      const synth::DancePlan& d = plan.dances[i];
      const synth::Song& song = songs[std::size_t(d.song)];
      const synth::DanceSpec spec =
          synth::PlannedDanceSpec(plan, d, song.beat_times, song.beats_per_bar);
      synth::SynthesizeDance(spec);
    });
  };

  std::printf("%-22s %7s %10s %10s %12s %14s %10s\n", "phase", "threads", "median s", "cpu s",
              "items/s", "x real time", "speed-up");
  struct Phase {
    const char* name;
    std::function<void()> work;
    double items;
    double output_seconds;
  };
  const std::vector<Phase> phases = {
      {"music (in memory)", render_music, double(plan.songs.size()), music_seconds},
      {"dances (in memory)", make_dances, double(plan.dances.size()), motion_seconds},
  };
  for (const Phase& phase : phases) {
    double baseline = 0.0;
    for (int threads : {1, all}) {
      ThreadLimit limit(threads);
      std::vector<Timing> timings;
      for (int r = 0; r < runs; ++r) timings.push_back(Measure(phase.work));
      const Timing t = Median(timings);
      if (threads == 1) baseline = t.wall;
      std::printf("%-22s %7d %10.2f %10.2f %12.1f %14.0f %9.2fx\n", phase.name, threads, t.wall,
                  t.cpu, phase.items / t.wall, phase.output_seconds / t.wall, baseline / t.wall);
      if (all == 1) break;
    }
  }

  // The whole command: render, synthesise, serialise and write every file.
  std::vector<Timing> timings;
  std::uint64_t bytes = 0;
  for (int r = 0; r < runs; ++r) {
    std::filesystem::remove_all(dir);
    NullProgress progress;
    synth::SyntheticCorpusSettings corpus;
    corpus.plan = settings;
    timings.push_back(
        Measure([&] { bytes = synth::WriteSyntheticCorpus(dir, corpus, progress).bytes; }));
  }
  const Timing t = Median(timings);
  std::printf("%-22s %7d %10.2f %10.2f %12.1f %14.0f %10s\n", "whole corpus to disk", all, t.wall,
              t.cpu, plan.dances.size() / t.wall, motion_seconds / t.wall, "");
  std::printf("\nwritten: %.0f MB in %s (%.0f MB/s)\n", bytes / 1e6, dir.c_str(),
              bytes / 1e6 / t.wall);
  std::filesystem::remove_all(dir);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  const Parsed parsed = ParseOptions(argc, argv, &o);
  if (parsed != Parsed::kRun) {
    std::fputs(kUsage, parsed == Parsed::kHelp ? stdout : stderr);
    return parsed == Parsed::kHelp ? 0 : 2;
  }
  try {
    if (o.mode == Options::Mode::kJointLimits) {
      PrintJointLimits(o.plan);
    } else if (o.mode == Options::Mode::kRealism) {
      o.realism.plan = o.plan;
      synth::PrintRealismReport(synth::MeasureRealism(o.realism), stdout);
    } else {
      PrintThroughput(o.plan, o.runs, o.dir);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_synth: %s\n", e.what());
    return 1;
  }
  return 0;
}
