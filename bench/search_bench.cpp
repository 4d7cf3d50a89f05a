// bench_search: generation speed, against an AIST++-sized synthetic database
// (60 songs x 23 dances of 13 s, about 5 hours of motion; built once in the work folder).
//   latency    one 60 s song on one thread: analysis, retrieval, kernel, DP, synthesis, writing
//   batch      100 songs of 30 s on 2 threads: songs per second
//   scaling    kernel and DP against the number of candidates, 500 to 5,000 (M = the 60 s song)
//   retrieval  10^5 and 10^6 synthetic music PDFs: FLANN against the exact scan, recall@10
//   throughput real 30 s FLAC songs (../shared/data/music, repeated to 48+): batch songs/s on 2
//              threads per output format with per-phase medians; one song's decode, resample and
//              analysis on one thread; writing a 30 s dance in each format against a raw write
//              of the same bytes (the floor); `choreo analyze` as a whole process against
//              `choreo --version` (the process start-up floor)
// Every figure is the median of --runs runs; ratios are against baselines of the same run.
//   bench_search [--workdir DIR] [--runs N] [--quick] [--only PART] [--json OUT] [--n-music N]
//                [--beam B] [--choreo PATH] [--baseline-choreo PATH]
// Targets: <= 100 ms for a 60 s song after analysis on one thread; >= 15 songs/s in batch on
// 2 cores (synthetic WAV songs), >= 25 songs/s over real FLAC songs in any format; writing any
// format <= 5 ms for a 30 s dance; synthesis <= 5 ms; `choreo analyze` <= 80 ms as a process;
// at 10^6 pieces a FLANN query >= 10x faster than the exact scan, recall@10 >= 0.95.
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <tbb/parallel_for.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "bench/quality/shared_folder.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/util/median.h"
#include "core/util/timing.h"
#include "indexer/index_builder.h"
#include "search/batch.h"
#include "search/benchmarks.h"
#include "search/generator.h"
#include "search/transition_costs.h"
#include "storage/audio_file.h"
#include "storage/audio_writer.h"
#include "storage/file_util.h"
#include "storage/motion_io.h"
#include "synth/corpus_plan.h"
#include "synth/corpus_writer.h"
#include "synth/music_style.h"
#include "synth/music_synthesizer.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using choreo::util::Clock;
using choreo::util::Since;
using nlohmann::json;
using namespace choreo;

using choreo::util::Median;

struct Options {
  std::string workdir = "bench-search";
  int runs = 5;
  bool quick = false;
  std::string only;
  std::string json;
  search::GenerateSettings generate;  // --n-music, --beam
  std::string choreo;                 // the choreo executable (default: beside bench/)
  std::string baseline_choreo;        // another build's, timed alternately (--baseline-choreo)
};

// The synthetic corpus and its database, made once per work folder and size.
std::string Database(const Options& o) {
  const int songs = o.quick ? 20 : 60, dances = o.quick ? 4 : 23;
  const fs::path dir =
      fs::path(o.workdir) / ("db-" + std::to_string(songs) + "x" + std::to_string(dances));
  const fs::path ready = dir / "bench-ready";
  if (fs::exists(ready)) return (dir / "db").string();
  NullProgress progress;
  synth::SyntheticCorpusSettings corpus;
  corpus.plan.songs = songs;
  corpus.plan.dances_per_song = dances;
  corpus.plan.seconds = 13.0;
  corpus.replace_other_settings = true;  // the work folder is the benchmark's own
  std::printf("making the synthetic corpus (%d songs x %d dances of 13 s) ...\n", songs, dances);
  std::fflush(stdout);
  auto start = Clock::now();
  synth::WriteSyntheticCorpus((dir / "corpus").string(), corpus, progress);
  std::printf("  %.1f s; indexing ...\n", Since(start));
  std::fflush(stdout);
  start = Clock::now();
  indexer::IndexSettings index;
  index.corpus.corpus = (dir / "corpus").string();
  index.output = (dir / "db").string();
  const indexer::IndexSummary summary = indexer::BuildDatabase(index, progress);
  std::printf("  %.1f s: %d tracks, %d segments, %.2f h of motion\n", Since(start), summary.tracks,
              summary.segments, summary.motion_hours);
  std::ofstream(ready) << "ok\n";
  return (dir / "db").string();
}

// A song of `seconds` in style `style` at `bpm`, as a WAV (made once).
std::string Song(const fs::path& folder, int style, double bpm, double seconds, int seed) {
  const fs::path path = folder / ("song-" + std::to_string(style) + "-" + std::to_string(seed) +
                                  "-" + std::to_string(int(seconds)) + "s.wav");
  if (fs::exists(path)) return path.string();
  fs::create_directories(folder);
  synth::SongSpec spec;
  spec.style = style;
  spec.bpm = bpm;
  spec.seconds = seconds;
  spec.seed = static_cast<std::uint64_t>(seed);
  const synth::Song song = synth::SynthesizeSong(spec);
  storage::WriteWav(path.string(), song.samples.data(), song.samples.size(), 1,
                    static_cast<int>(song.sample_rate));
  return path.string();
}

void Latency(const Options& o, const search::Generator& generator, json& out) {
  const std::string song = Song(fs::path(o.workdir) / "songs", 0, 120.0, 60.0, 1);
  ThreadLimit one(1);
  const search::LatencyMeasurement m = search::MeasureLatency(
      generator, song, (fs::path(o.workdir) / "latency.pkl").string(), o.generate, o.runs);
  std::printf(
      "\n== latency: one 60 s song, 1 thread, %d candidates, %d beat intervals "
      "(median of %d) ==\n",
      m.candidates, m.beat_intervals, o.runs);
  const search::PhaseTimings& t = m.median;
  const search::PhaseTimings& c = m.cpu;
  const std::tuple<const char*, double, double> phases[] = {
      {"analysis", t.analysis, c.analysis},
      {"retrieval", t.retrieval, c.retrieval},
      {"kernel", t.kernel, c.kernel},
      {"dp", t.dp, c.dp},
      {"synthesis", t.synthesis, c.synthesis},
      {"writing (pkl)", t.writing, c.writing},
      {"after analysis", m.after_analysis, m.cpu_after_analysis}};
  std::printf("%-16s %10s %10s\n", "phase", "wall ms", "cpu ms");
  json j = {{"candidates", m.candidates}, {"beat_intervals", m.beat_intervals}};
  for (const auto& [name, wall, cpu] : phases) {
    std::printf("%-16s %10.1f %10.1f\n", name, 1e3 * wall, 1e3 * cpu);
    j[name] = {{"wall", wall}, {"cpu", cpu}};
  }
  std::printf("target: <= 100 ms after analysis -> %s (wall), %s (cpu)\n",
              m.after_analysis <= 0.1 ? "met" : "NOT met",
              m.cpu_after_analysis <= 0.1 ? "met" : "NOT met");
  out["latency"] = j;
}

void Batch(const Options& o, const search::Generator& generator, json& out) {
  const int count = o.quick ? 20 : 100;
  const fs::path folder = fs::path(o.workdir) / "batch-songs";
  std::vector<std::string> songs(count);
  const int styles = static_cast<int>(synth::MusicStyles().size());
  tbb::parallel_for(0, count, [&](int i) {
    songs[i] = Song(folder, i % styles, 80.0 + (i * 7) % 80, 30.0, 100 + i);
  });
  const std::vector<search::BatchJob> jobs =
      search::PlanBatch(songs, (fs::path(o.workdir) / "batch-out").string(), "pkl");
  ThreadLimit two(2);
  int failed = 0;
  const int runs = std::max(1, o.runs / 2);
  const double rate = search::MeasureBatch(generator, jobs, o.generate, runs, &failed);
  std::printf("\n== batch: %d songs of 30 s, 2 threads (median of %d) ==\n", count, runs);
  if (failed > 0) std::printf("  %d songs failed\n", failed);
  std::printf("songs per second: %.1f (target >= 15: %s)\n", rate, rate >= 15 ? "met" : "NOT met");
  out["batch"] = {{"songs", count}, {"song_seconds", 30}, {"songs_per_second", rate}};
}

// The first `size` candidates of the pool of the pieces closest to the song.
search::CandidatePool PoolOfSize(const search::Generator& generator,
                                 const search::SongAnalysis& song, int size) {
  const auto order =
      generator.retriever().Query(song.pdf.data(), int(generator.index().music.size()));
  std::vector<int> pieces;
  search::CandidatePool pool;
  for (const search::Neighbor& n : order) {
    pieces.push_back(n.index);
    pool = search::MakeCandidatePool(generator.index(), pieces, song.segment_lengths);
    if (pool.size() >= size) break;
  }
  const int C = std::min(size, pool.size()), K = pool.clusters;
  pool.segments.resize(C);
  pool.lengths.resize(C);
  pool.histograms.resize(std::size_t(C) * K);
  pool.predecessor.resize(C);
  pool.first_joints.resize(std::size_t(C) * 72);
  pool.last_joints.resize(std::size_t(C) * 72);
  return pool;
}

void Scaling(const Options& o, const search::Generator& generator, json& out) {
  const std::string path = Song(fs::path(o.workdir) / "songs", 0, 120.0, 60.0, 1);
  const search::SongAnalysis song = search::AnalyzeSong(
      storage::AnalyzeAudioFile(path), generator.index().codebook, generator.pdf_epsilon());
  std::printf(
      "\n== scaling: kernel and DP against candidates, M = %d beat intervals "
      "(median of %d) ==\n",
      song.segments(), o.runs);
  std::printf("%10s %12s %12s %14s %12s %12s\n", "candidates", "kernel 1t", "kernel 2t",
              "pairs/s/core", "dp beam 1t", "dp exact 1t");
  json rows = json::array();
  const std::vector<int> sizes =
      o.quick ? std::vector<int>{500, 1000} : std::vector<int>{500, 1000, 2000, 5000};
  for (int size : sizes) {
    const search::CandidatePool pool = PoolOfSize(generator, song, size);
    const int C = pool.size();
    std::vector<double> k1, k2, beam, exact;
    std::vector<float> transitions;
    for (int r = 0; r < o.runs; ++r) {
      {
        ThreadLimit one(1);
        auto start = Clock::now();
        transitions = search::TransitionCosts(pool);
        k1.push_back(Since(start));
      }
      ThreadLimit two(2);
      auto start = Clock::now();
      transitions = search::TransitionCosts(pool);
      k2.push_back(Since(start));
    }
    search::DpProblem p;
    p.steps = song.segments();
    p.candidates = C;
    p.bins = pool.clusters;
    p.input_lengths = song.segment_lengths.data();
    p.input_pdfs = song.cumulative_pdfs.data();
    p.candidate_lengths = pool.lengths.data();
    p.candidate_histograms = pool.histograms.data();
    p.transitions = transitions.data();
    search::DpSettings settings;
    settings.pdf_epsilon = generator.pdf_epsilon();
    ThreadLimit one(1);
    for (int r = 0; r < o.runs; ++r) {
      auto start = Clock::now();
      search::SolveDp(p, settings);
      beam.push_back(Since(start));
    }
    if (C <= 2000) {
      search::DpSettings e = settings;
      e.beam = 0;
      for (int r = 0; r < std::max(1, o.runs / 2); ++r) {
        auto start = Clock::now();
        search::SolveDp(p, e);
        exact.push_back(Since(start));
      }
    }
    const double pairs = double(C) * C / Median(k1);
    std::printf("%10d %10.1fms %10.1fms %14.3g %10.1fms ", C, 1e3 * Median(k1), 1e3 * Median(k2),
                pairs, 1e3 * Median(beam));
    if (exact.empty()) {
      std::printf("%12s\n", "-");
    } else {
      std::printf("%10.1fms\n", 1e3 * Median(exact));
    }
    rows.push_back({{"candidates", C},
                    {"kernel_1t", Median(k1)},
                    {"kernel_2t", Median(k2)},
                    {"kernel_pairs_per_second_1t", pairs},
                    {"dp_beam_1t", Median(beam)},
                    {"dp_exact_1t", exact.empty() ? json(nullptr) : json(Median(exact))}});
  }
  out["scaling"] = rows;
}

double ThreadCpu() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// The real FLAC songs, each linked `copies` times into the work folder so the batch has 48+.
std::vector<std::string> RealSongs(const Options& o) {
  std::vector<fs::path> flacs;
  const fs::path music = fs::path(bench::SharedFolder()) / "data" / "music";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(music, ec)) {
    if (e.path().extension() == ".flac") flacs.push_back(fs::absolute(e.path()));
  }
  std::sort(flacs.begin(), flacs.end());
  std::vector<std::string> songs;
  if (flacs.empty()) return songs;
  const fs::path folder = fs::path(o.workdir) / "real-songs";
  fs::create_directories(folder);
  const int copies = int((o.quick ? 16 : 48) + flacs.size() - 1) / int(flacs.size());
  for (int c = 0; c < copies; ++c) {
    for (const fs::path& flac : flacs) {
      const fs::path link = folder / (flac.stem().string() + "-" + std::to_string(c) + ".flac");
      if (!fs::exists(link)) fs::create_symlink(flac, link);
      songs.push_back(link.string());
    }
  }
  return songs;
}

struct ProcessTime {
  double wall = 0.0, cpu = 0.0;  // seconds; cpu: user + system of the child
};

// Runs `args` as a child process (output to /dev/null); its wall and CPU time.
ProcessTime RunProcess(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  const auto start = Clock::now();
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) != 0) {
    posix_spawn_file_actions_destroy(&actions);
    throw std::runtime_error("cannot run " + args[0]);
  }
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  ProcessTime t;
  t.wall = Since(start);
  t.cpu = double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
          1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(args[0] + " " + args[1] + " failed");
  }
  return t;
}

void ThroughputBatch(const Options& o, const search::Generator& generator,
                     const std::vector<std::string>& songs, json& out) {
  std::printf(
      "\n== throughput: choreo batch over %zu real 30 s FLAC songs, 2 threads, per format "
      "(songs/s: median of %d runs; phases: median over the songs of the last run, wall ms) ==\n",
      songs.size(), std::max(1, o.runs / 2));
  std::printf("%-8s %9s %9s %9s %9s %9s %9s\n", "format", "songs/s", "analysis", "kernel", "dp",
              "synthesis", "writing");
  ThreadLimit two(2);
  json rows = json::array();
  for (const char* format : {"bvh", "pkl", "npz", "h5", "gltf", "glb"}) {
    const std::vector<search::BatchJob> jobs =
        search::PlanBatch(songs, (fs::path(o.workdir) / "real-out").string(), format);
    search::BatchSettings batch;
    batch.generate = o.generate;
    batch.skip_finished = false;
    NullProgress progress;
    std::vector<double> rates;
    search::BatchSummary last;
    for (int r = 0; r < std::max(1, o.runs / 2); ++r) {
      last = search::RunBatch(generator, jobs, batch, progress);
      rates.push_back(last.SongsPerSecond());
    }
    std::vector<double> phase[5];
    for (const search::SongOutcome& s : last.songs) {
      const search::PhaseTimings& t = s.timings;
      const double values[5] = {t.analysis, t.kernel, t.dp, t.synthesis, t.writing};
      for (int k = 0; k < 5; ++k) phase[k].push_back(values[k]);
    }
    std::printf("%-8s %9.1f %7.1fms %7.1fms %7.1fms %7.1fms %7.1fms%s\n", format, Median(rates),
                1e3 * Median(phase[0]), 1e3 * Median(phase[1]), 1e3 * Median(phase[2]),
                1e3 * Median(phase[3]), 1e3 * Median(phase[4]),
                last.failed ? "  (some songs failed)" : "");
    rows.push_back({{"format", format},
                    {"songs_per_second", Median(rates)},
                    {"analysis", Median(phase[0])},
                    {"kernel", Median(phase[1])},
                    {"dp", Median(phase[2])},
                    {"synthesis", Median(phase[3])},
                    {"writing", Median(phase[4])}});
  }
  std::printf("target: >= 25 songs/s in every format\n");
  out["throughput"]["batch"] = rows;
}

// One song's analysis phase split in its parts, one thread, thread CPU time.
void ThroughputAnalysis(const Options& o, const std::string& song, json& out) {
  ThreadLimit one(1);
  const double rate = audio::AnalysisSampleRate(60.0);
  std::vector<double> decode, resample, analysis;
  for (int r = 0; r < o.runs; ++r) {
    double c0 = ThreadCpu();
    const storage::DecodedAudio native = storage::LoadAudio(song, 0.0);
    decode.push_back(ThreadCpu() - c0);
    c0 = ThreadCpu();
    const storage::DecodedAudio decoded = storage::LoadAudio(song, rate);
    resample.push_back(std::max(0.0, ThreadCpu() - c0 - decode.back()));
    c0 = ThreadCpu();
    const audio::MusicFeatures f =
        audio::AnalyzeSamples(decoded.samples.data(), decoded.samples.size(), {});
    analysis.push_back(ThreadCpu() - c0);
    if (f.frame_count <= 0 || native.samples.empty()) throw std::runtime_error("no features");
  }
  std::printf(
      "\n== throughput: one real song's analysis phase, 1 thread, thread CPU ms (median of %d) "
      "==\n%-10s %8.1f\n%-10s %8.1f\n%-10s %8.1f   (target <= 10 ms)\n",
      o.runs, "decode", 1e3 * Median(decode), "resample", 1e3 * Median(resample), "analysis",
      1e3 * Median(analysis));
  out["throughput"]["analysis_phase"] = {{"song", song},
                                         {"decode", Median(decode)},
                                         {"resample", Median(resample)},
                                         {"analysis", Median(analysis)}};
}

// Writing one 30 s dance in each format, against a raw atomic write of the file's own bytes.
void ThroughputWriting(const Options& o, const search::Generator& generator,
                       const std::string& song, json& out) {
  ThreadLimit one(1);
  const search::Generation g = generator.GenerateForFile(song, o.generate);
  std::printf(
      "\n== throughput: writing a %d-frame dance, 1 thread, thread CPU ms (median of %d); raw "
      "= the same bytes written atomically, the floor ==\n",
      g.dance.motion.FrameCount(), o.runs);
  std::printf("%-14s %9s %9s %9s %10s\n", "format", "write", "raw", "ratio", "bytes");
  json rows = json::array();
  for (const char* format : {"bvh", "pkl", "npz", "h5", "h5 compress", "gltf", "glb"}) {
    const std::string extension = std::string(format).substr(0, std::string(format).find(' '));
    const std::string path = (fs::path(o.workdir) / "write-test.").string() + extension;
    storage::MotionWriteOptions options;
    options.compress = std::string(format) == "h5 compress";
    std::vector<double> write, raw;
    std::string bytes;
    for (int r = 0; r < o.runs; ++r) {
      double start = ThreadCpu();  // CPU, not wall: the machine may be shared
      storage::WriteMotion(path, g.dance.motion, options);
      write.push_back(ThreadCpu() - start);
      bytes = storage::ReadFile(path);
      start = ThreadCpu();
      storage::WriteFileAtomically(path, bytes);
      raw.push_back(ThreadCpu() - start);
    }
    std::printf("%-14s %7.2fms %7.2fms %8.1fx %10zu\n", format, 1e3 * Median(write),
                1e3 * Median(raw), Median(write) / Median(raw), bytes.size());
    rows.push_back({{"format", format},
                    {"write", Median(write)},
                    {"raw_write", Median(raw)},
                    {"bytes", bytes.size()}});
  }
  std::printf("target: <= 5 ms in every format (h5 compress is the --compress option)\n");
  out["throughput"]["writing"] = rows;
}

// `choreo analyze` as a user runs it, against a process that starts and does nothing.
// With --baseline-choreo, each command also runs on that binary, alternately with this one (so
// both see the same load), and the CPU ratio baseline / this is printed.
void ThroughputAnalyzeProcess(const Options& o, const std::string& song, json& out) {
  const std::string h5 = (fs::path(o.workdir) / "analyze-test.h5").string();
  const std::vector<std::pair<std::string, std::vector<std::string>>> commands = {
      {"choreo --version (start-up floor)", {"--version"}},
      {"choreo analyze SONG", {"analyze", song, "-q"}},
      {"choreo analyze SONG -o OUT.h5", {"analyze", song, "-o", h5, "-q"}},
      {"  ... --compress", {"analyze", song, "-o", h5, "-q", "--compress"}}};
  const bool ab = !o.baseline_choreo.empty();
  std::printf(
      "\n== throughput: whole processes, a real 30 s FLAC, ms (median of %d); cpu = user + "
      "system of the process%s ==\n%-36s %9s %9s",
      o.runs, ab ? "; base = --baseline-choreo, run alternately" : "", "command", "wall", "cpu");
  std::printf(ab ? " %9s %9s\n" : "\n", "base cpu", "ratio");
  json rows = json::array();
  for (const auto& [name, args] : commands) {
    std::vector<double> wall, cpu, base_cpu;
    for (int r = 0; r < o.runs; ++r) {
      std::vector<std::string> argv = {o.choreo};
      argv.insert(argv.end(), args.begin(), args.end());
      const ProcessTime t = RunProcess(argv);
      wall.push_back(t.wall);
      cpu.push_back(t.cpu);
      if (ab) {
        argv.front() = o.baseline_choreo;
        base_cpu.push_back(RunProcess(argv).cpu);
      }
    }
    std::printf("%-36s %7.1fms %7.1fms", name.c_str(), 1e3 * Median(wall), 1e3 * Median(cpu));
    json row = {{"command", name}, {"wall", Median(wall)}, {"cpu", Median(cpu)}};
    if (ab) {
      std::printf(" %7.1fms %8.2fx", 1e3 * Median(base_cpu), Median(base_cpu) / Median(cpu));
      row["baseline_cpu"] = Median(base_cpu);
    }
    std::printf("\n");
    rows.push_back(row);
  }
  std::printf("target: choreo analyze SONG -o OUT.h5 <= 80 ms\n");
  out["throughput"]["analyze_process"] = rows;
}

void Throughput(const Options& o, const search::Generator& generator, json& out) {
  const std::vector<std::string> songs = RealSongs(o);
  if (songs.empty()) {
    std::printf("\n== throughput: skipped, no FLAC songs in %s/data/music ==\n",
                bench::SharedFolder().c_str());
    return;
  }
  ThroughputBatch(o, generator, songs, out);
  ThroughputAnalysis(o, songs.front(), out);
  ThroughputWriting(o, generator, songs.front(), out);
  if (fs::exists(o.choreo)) {
    ThroughputAnalyzeProcess(o, songs.front(), out);
  } else {
    std::printf("\n(no choreo executable at %s: give --choreo PATH)\n", o.choreo.c_str());
  }
}

void Retrieval(const Options& o, json& out) {
  std::printf(
      "\n== retrieval: synthetic music PDFs (32 bins, 100 styles), 1 thread, 100 "
      "queries ==\n");
  std::printf("%10s %10s %12s %12s %9s %10s\n", "pieces", "build", "exact", "flann", "speedup",
              "recall@10");
  json rows = json::array();
  const std::vector<std::size_t> sizes =
      o.quick ? std::vector<std::size_t>{10000, 100000} : std::vector<std::size_t>{100000, 1000000};
  ThreadLimit one(1);
  search::SyntheticPdfSettings pdfs;
  pdfs.styles = 100;
  for (std::size_t n : sizes) {
    const search::RetrievalMeasurement m = search::MeasureRetrieval(n, 100, pdfs);
    std::printf("%10zu %9.1fs %10.3fms %10.3fms %8.1fx %10.3f\n", n, m.build_seconds,
                1e3 * m.exact_seconds, 1e3 * m.flann_seconds, m.Speedup(), m.recall_at_10);
    rows.push_back({{"pieces", n},
                    {"build_seconds", m.build_seconds},
                    {"exact_query", m.exact_seconds},
                    {"flann_query", m.flann_seconds},
                    {"speedup", m.Speedup()},
                    {"recall_at_10", m.recall_at_10}});
  }
  std::printf("target at 10^6: >= 10x and recall@10 >= 0.95\n");
  out["retrieval"] = rows;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--workdir")
      o.workdir = next();
    else if (a == "--runs")
      o.runs = std::max(1, std::atoi(next().c_str()));
    else if (a == "--quick")
      o.quick = true;
    else if (a == "--only")
      o.only = next();
    else if (a == "--json")
      o.json = next();
    else if (a == "--n-music")
      o.generate.n_music = std::max(1, std::atoi(next().c_str()));
    else if (a == "--beam")
      o.generate.dp.beam = std::max(0, std::atoi(next().c_str()));
    else if (a == "--choreo")
      o.choreo = next();
    else if (a == "--baseline-choreo")
      o.baseline_choreo = next();
    else {
      std::fprintf(stderr,
                   "usage: bench_search [--workdir DIR] [--runs N] [--quick] "
                   "[--only latency|batch|scaling|retrieval|throughput] [--json OUT] "
                   "[--n-music N] [--beam B] [--choreo PATH] [--baseline-choreo PATH]\n");
      return 2;
    }
  }
  if (o.choreo.empty()) o.choreo = (fs::path(argv[0]).parent_path() / ".." / "choreo").string();
  try {
    json out = {{"hardware_threads", HardwareThreads()}, {"runs", o.runs}, {"quick", o.quick}};
    const auto wants = [&](const char* part) { return o.only.empty() || o.only == part; };
    if (wants("latency") || wants("batch") || wants("scaling") || wants("throughput")) {
      auto index =
          std::make_shared<const storage::DatabaseIndex>(storage::ReadDatabaseIndex(Database(o)));
      std::printf("database: %zu tracks, %zu music pieces, %zu segments\n", index->tracks.size(),
                  index->music.size(), index->segments.size());
      const search::Generator generator(index);
      if (wants("latency")) Latency(o, generator, out);
      if (wants("batch")) Batch(o, generator, out);
      if (wants("scaling")) Scaling(o, generator, out);
      if (wants("throughput")) Throughput(o, generator, out);
    }
    if (wants("retrieval")) Retrieval(o, out);
    if (!o.json.empty()) std::ofstream(o.json) << out.dump(2) << "\n";
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_search: %s\n", e.what());
    return 1;
  }
  return 0;
}
