#include "cli/scale_bench.h"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/util/median.h"
#include "storage/file_util.h"

namespace choreo::cli {
namespace {

using util::Median;
namespace fs = std::filesystem;

struct Measured {
  double wall = 0.0;
  double peak_rss_mb = 0.0;  // the largest process of the run (one rank)
  std::string out;
};

// Runs `command` through /bin/sh; wall time, and the peak RSS of its largest process (Linux
// reports the maximum over the waited-for descendants, so every MPI rank counts).
Measured Run(const std::string& command, const fs::path& log) {
  const std::string full = command + " >'" + log.string() + "' 2>&1";
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  Require(pid >= 0, ErrorKind::kIo, "bench --scale: cannot fork");
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", full.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  struct rusage usage {};
  ::wait4(pid, &status, 0, &usage);
  Measured m;
  m.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  m.peak_rss_mb = usage.ru_maxrss / 1024.0;
  m.out = storage::ReadFile(log.string());
  Require(WIFEXITED(status) && WEXITSTATUS(status) == 0, ErrorKind::kIo,
          "bench --scale: `" + command + "` failed (see " + log.string() + ")");
  return m;
}

// "pass 1   12.34 s" and the like from `choreo index`'s summary.
double Phase(const std::string& out, const std::string& phase) {
  std::smatch match;
  if (std::regex_search(out, match, std::regex(phase + R"(\s+([0-9.]+) s)"))) {
    return std::stod(match[1]);
  }
  return 0.0;
}

int Number(const std::string& out, const std::string& pattern) {
  std::smatch match;
  return std::regex_search(out, match, std::regex(pattern)) ? std::stoi(match[1]) : 0;
}

struct Config {
  std::string name;
  int ranks;    // 0 = no mpirun
  int threads;  // -j
};

std::string Launcher(const Config& c, const std::string& self) {
  if (c.ranks == 0) return "'" + self + "'";
  // (choreo itself makes a waiting rank yield its core and a one-node job skip UCX.)
  return "OMPI_MCA_btl_vader_single_copy_mechanism=none "
         "mpirun --allow-run-as-root "
         "--oversubscribe --bind-to none -n " +
         std::to_string(c.ranks) + " '" + self + "'";
}

// The synthetic corpus every configuration runs on.
struct ScaleCorpus {
  int songs, dances, seconds;
  fs::path dir;
};

ScaleCorpus SynthesiseCorpus(bool quick, const fs::path& work, const std::string& self) {
  // Large enough that mpirun's fixed start-up and MPI_Init/MPI_Finalize (about 0.35 s a job
  // here) are a small part of each run, small enough that the whole bench takes 1-2 minutes.
  const ScaleCorpus c{quick ? 6 : 48, quick ? 3 : 8, quick ? 12 : 40, work / "scale-corpus"};
  fs::remove_all(c.dir);
  Run("'" + self + "' synth -q -o '" + c.dir.string() + "' --songs " + std::to_string(c.songs) +
          " --dances-per-song " + std::to_string(c.dances) + " --seconds " +
          std::to_string(c.seconds) + " --seed 11",
      work / "synth.log");
  return c;
}

// The median walls (and batch peak RSS) of each configuration, and the output of the first
// single-rank index run, which the model reads.
struct Timings {
  std::vector<double> index_wall, batch_wall, batch_rss;
  std::string index_r1_out;
};

Timings MeasureConfigs(const std::vector<Config>& configs, const ScaleCorpus& corpus,
                       const fs::path& work, const std::string& self, int runs) {
  Timings t;
  for (const Config& c : configs) {
    std::vector<double> index_runs, batch_runs, rss;
    for (int run = 0; run < runs; ++run) {
      const fs::path db = work / "scale-db";
      fs::remove_all(db);
      const Measured index =
          Run(Launcher(c, self) + " index '" + corpus.dir.string() + "' -o '" + db.string() +
                  "' --split all --no-cache --shard-frames 20000 -j " + std::to_string(c.threads),
              work / "index.log");
      if (c.ranks == 1 && run == 0) t.index_r1_out = index.out;
      index_runs.push_back(index.wall);
      const Measured batch =
          Run(Launcher(c, self) + " batch -q --force '" + db.string() + "' '" +
                  (corpus.dir / "music").string() + "' -o '" + (work / "scale-out").string() +
                  "' -j " + std::to_string(c.threads),
              work / "batch.log");
      batch_runs.push_back(batch.wall);
      rss.push_back(batch.peak_rss_mb);
    }
    t.index_wall.push_back(Median(index_runs));
    t.batch_wall.push_back(Median(batch_runs));
    t.batch_rss.push_back(Median(rss));
  }
  return t;
}

// The measured table; returns its figures for the JSON report.
nlohmann::json PrintMeasured(const std::vector<Config>& configs, const ScaleCorpus& corpus,
                             const Timings& t, int runs, double startup) {
  nlohmann::json figures = nlohmann::json::array();
  std::printf("\nchoreo bench --scale: %d songs x %d dances x %d s, median of %d run%s each\n",
              corpus.songs, corpus.dances, corpus.seconds, runs, runs == 1 ? "" : "s");
  std::printf("%-20s %12s %12s %12s %14s\n", "configuration", "index (s)", "vs -j 2", "batch (s)",
              "batch RSS/rank");
  for (std::size_t i = 0; i < configs.size(); ++i) {
    std::printf("%-20s %12.2f %11.2fx %12.2f %11.0f MB\n", configs[i].name.c_str(), t.index_wall[i],
                t.index_wall[i] / t.index_wall[0], t.batch_wall[i], t.batch_rss[i]);
    figures.push_back({{"configuration", configs[i].name},
                       {"index_seconds", t.index_wall[i]},
                       {"batch_seconds", t.batch_wall[i]},
                       {"batch_peak_rss_mb_per_rank", t.batch_rss[i]}});
  }
  std::printf("batch at 2 ranks: %.2fx one rank; index at 2 ranks: %.2fx the wall of -j 2\n",
              t.batch_wall[1] / t.batch_wall[2], t.index_wall[2] / t.index_wall[0]);
  std::printf("mpirun -n 2 choreo --version (start-up, MPI_Init, MPI_Finalize): %.2f s\n", startup);
  return figures;
}

// The model, from the single-rank parts (docs/scale.md, "Model").
void PrintModel(const ScaleCorpus& corpus, const Timings& t) {
  const int songs = corpus.songs;
  const int files = songs + songs * corpus.dances;
  const double pass1 = Phase(t.index_r1_out, "pass 1"),
               codebook = Phase(t.index_r1_out, "codebook"),
               pass2 = Phase(t.index_r1_out, "pass 2");
  const int iterations = std::max(1, Number(t.index_r1_out, R"(([0-9]+) Lloyd iterations)"));
  const int shards = std::max(1, Number(t.index_r1_out, R"(([0-9]+) shards,)"));
  const double music_frames = double(songs) * corpus.seconds * 60.0;
  const double per_file = pass1 / files, per_frame_iteration = codebook / iterations / music_frames;
  const double per_shard = pass2 / shards, per_song = t.batch_wall[1] / songs;
  // 100x AIST++: 140 800 motion files and 6 000 music pieces of ~90 s (500 h of motion).
  const double big_files = 140800 + 6000, big_frames = 6000 * 90.0 * 60.0;
  const double big_shards = 500.0 * 3600 * 60 / 262144.0;
  const double lloyd_bytes = std::ceil(big_frames / 4096) * (32 * 16 + 32 + 2) * 8.0;
  const double bandwidth = 1e9, latency = 20e-6;  // an assumed cluster network: 1 GB/s, 20 us
  std::printf(
      "\nmodel parts (1 rank): pass 1 %.3f s/file, Lloyd %.2f ns/frame/iteration, pass 2 %.3f "
      "s/shard, batch %.3f s/song; at 100x AIST++ each Lloyd iteration all-gathers %.1f MB of "
      "block partials\n",
      per_file, 1e9 * per_frame_iteration, per_shard, per_song, lloyd_bytes / 1e6);
  std::printf("%-6s %16s %10s %18s %10s\n", "ranks", "index 100x (h)", "efficiency",
              "batch 1e6 songs (h)", "efficiency");
  for (int r : {1, 16, 64, 256}) {
    const double log_r = std::log2(std::max(2, r));
    const double reduce =
        r == 1 ? 0.0 : iterations * 2 * (latency * log_r + lloyd_bytes / bandwidth);
    const double gather_features = r == 1 ? 0.0 : big_frames * 34 * 4 / bandwidth;
    const double index_1 = per_file * big_files + per_frame_iteration * iterations * big_frames +
                           per_shard * big_shards;
    const double index_r = per_file * big_files / r + gather_features +
                           per_frame_iteration * iterations * big_frames / r + reduce +
                           per_shard * std::ceil(big_shards / r);
    const double batch_1 = 1e6 * per_song,
                 batch_r = 1e6 * per_song / r + per_song;  // + the last song
    std::printf("%-6d %16.2f %9.0f%% %18.2f %9.0f%%\n", r, index_r / 3600,
                100 * index_1 / (r * index_r), batch_r / 3600, 100 * batch_1 / (r * batch_r));
  }
  std::printf(
      "model leaves out: stragglers and imbalance, the shared filesystem's bandwidth (shards, "
      "cache, songs), rank start-up under the scheduler, and memory: every rank holds all "
      "music features (%.1f GB at 100x AIST++)\n",
      big_frames * 34 * 4 / 1e9);
}

}  // namespace

void RunScaleBench(const ScaleBenchOptions& o) {
  const fs::path work = o.workdir;
  fs::create_directories(work);
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  Require(std::system("command -v mpirun >/dev/null 2>&1") == 0, ErrorKind::kNotFound,
          "bench --scale: mpirun not found (install openmpi-bin; scripts/setup-debian.sh)");
  const ScaleCorpus corpus = SynthesiseCorpus(o.quick, work, self);
  const std::vector<Config> configs = {
      {"1 process -j 2", 0, 2}, {"mpirun -n 1 -j 1", 1, 1}, {"mpirun -n 2 -j 1", 2, 1}};
  // mpirun's own cost: start-up, MPI_Init and MPI_Finalize of a job that does nothing.
  std::vector<double> startup_runs;
  for (int run = 0; run < o.runs; ++run) {
    startup_runs.push_back(
        Run(Launcher(configs[2], self) + " --version", work / "startup.log").wall);
  }
  const double startup = Median(startup_runs);
  const Timings timings = MeasureConfigs(configs, corpus, work, self, o.runs);

  const nlohmann::json figures = PrintMeasured(configs, corpus, timings, o.runs, startup);
  PrintModel(corpus, timings);
  if (!o.json.empty()) {
    storage::WriteFileAtomically(
        o.json,
        nlohmann::json{{"scale", figures}, {"mpirun_startup_seconds", startup}}.dump(2) + "\n");
  }
}

}  // namespace choreo::cli
