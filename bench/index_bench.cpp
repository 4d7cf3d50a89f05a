// bench_index: the cost of `choreo index` on synthetic corpora the size of AIST++ (60 songs x 23
// dances, about 5 h of 60 fps motion) and larger, on a fixed number of threads.
//
//   bench_index [--work DIR] [--scales 1,4] [--runs 3] [--threads 2] [--seconds 13]
//
// Scale s is 60 songs x 23 dances of s x 13 s each (music and motion both grow s times). Each
// corpus is made once with the synth engineer's WriteSyntheticCorpus (what `choreo synth` runs)
// and kept in DIR for later runs. Every build runs in a child process (this binary re-executed
// with --child) so that its peak memory and CPU time come from wait4's rusage of that build
// alone; the cache is off, so each run does all the work. The table shows medians over the runs
// and, as the baseline measured in the same run, each scale's cost relative to scale 1.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/util/median.h"
#include "indexer/index_builder.h"
#include "synth/corpus_writer.h"

namespace {

using choreo::util::Median;
namespace fs = std::filesystem;
using namespace choreo;

struct Options {
  std::string work = "bench-index-work";
  std::vector<int> scales = {1, 4};
  int runs = 3;
  int threads = 2;
  double seconds = 13.0;  // AIST++: 1408 sequences, 5.2 h -> about 13 s each
  // --child CORPUS DB: one build, its summary as JSON on stdout.
  std::string child_corpus, child_db;
};

Options Parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw Error(ErrorKind::kUsage, a + " needs a value");
      return argv[++i];
    };
    if (a == "--work") {
      o.work = next();
    } else if (a == "--scales") {
      o.scales.clear();
      std::stringstream list(next());
      std::string item;
      while (std::getline(list, item, ',')) o.scales.push_back(std::stoi(item));
    } else if (a == "--runs") {
      o.runs = std::stoi(next());
    } else if (a == "--threads") {
      o.threads = std::stoi(next());
    } else if (a == "--seconds") {
      o.seconds = std::stod(next());
    } else if (a == "--child") {
      o.child_corpus = next();
      o.child_db = next();
    } else {
      throw Error(
          ErrorKind::kUsage,
          "usage: bench_index [--work DIR] [--scales 1,4] [--runs N] [--threads N] [--seconds S]");
    }
  }
  return o;
}

int RunChild(const Options& o) {
  ThreadLimit limit(o.threads);
  indexer::IndexSettings settings;
  settings.corpus.corpus = o.child_corpus;
  settings.output = o.child_db;
  settings.use_cache = false;
  NullProgress progress;
  const indexer::IndexSummary s = indexer::BuildDatabase(settings, progress);
  const nlohmann::json j = {{"tracks", s.tracks},
                            {"music", s.music},
                            {"frames", s.frames},
                            {"hours", s.motion_hours},
                            {"segments", s.segments},
                            {"shards", s.shards},
                            {"bytes", s.database_bytes},
                            {"pass1", s.pass1_seconds},
                            {"codebook", s.codebook_seconds},
                            {"pass2", s.pass2_seconds},
                            {"pass1_cpu", s.pass1_cpu},
                            {"codebook_cpu", s.codebook_cpu},
                            {"pass2_cpu", s.pass2_cpu},
                            {"problems", s.problems.size()}};
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

struct RunResult {
  nlohmann::json summary;
  double wall = 0, cpu = 0, peak_mb = 0;
};

RunResult RunBuild(const std::string& self, const Options& o, const std::string& corpus,
                   const std::string& db) {
  fs::remove_all(db);
  int out[2];
  Require(::pipe(out) == 0, ErrorKind::kIo, "pipe failed");
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();  // before any TBB thread exists in this process
  if (pid == 0) {
    ::dup2(out[1], 1);
    ::close(out[0]);
    const std::string threads = std::to_string(o.threads);
    ::execl(self.c_str(), self.c_str(), "--child", corpus.c_str(), db.c_str(), "--threads",
            threads.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  ::close(out[1]);
  std::string text;
  char buffer[4096];
  ssize_t got;
  while ((got = ::read(out[0], buffer, sizeof buffer)) > 0) text.append(buffer, std::size_t(got));
  ::close(out[0]);
  int status = 0;
  struct rusage usage {};
  ::wait4(pid, &status, 0, &usage);
  RunResult r;
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Require(WIFEXITED(status) && WEXITSTATUS(status) == 0, ErrorKind::kInternal,
          "the indexing child failed on " + corpus);
  r.summary = nlohmann::json::parse(text);
  r.cpu = usage.ru_utime.tv_sec + usage.ru_utime.tv_usec * 1e-6 + usage.ru_stime.tv_sec +
          usage.ru_stime.tv_usec * 1e-6;
  r.peak_mb = usage.ru_maxrss / 1024.0;  // kB on Linux
  return r;
}

// Makes the corpus of one scale in a child too, so this process never starts TBB threads
// before it forks the builds.
void EnsureCorpus(const std::string& folder, double seconds) {
  if (fs::exists(fs::path(folder) / "synth.json")) return;
  std::fprintf(stderr, "making %s (60 songs x 23 dances of %.0f s)...\n", folder.c_str(), seconds);
  const pid_t pid = ::fork();
  if (pid == 0) {
    try {
      synth::SyntheticCorpusSettings settings;
      settings.plan.songs = 60;
      settings.plan.dances_per_song = 23;
      settings.plan.seconds = seconds;
      NullProgress progress;
      synth::WriteSyntheticCorpus(folder, settings, progress);
      _exit(0);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "synth failed: %s\n", e.what());
      _exit(1);
    }
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  Require(WIFEXITED(status) && WEXITSTATUS(status) == 0, ErrorKind::kInternal,
          folder + ": could not make the corpus");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = Parse(argc, argv);
    if (!o.child_corpus.empty()) return RunChild(o);
    const std::string self = fs::canonical("/proc/self/exe").string();
    fs::create_directories(o.work);

    // Per scale: the medians of each measured quantity over the runs.
    const std::vector<std::string> metrics = {"pass1",        "pass1_cpu", "codebook",
                                              "codebook_cpu", "pass2",     "pass2_cpu",
                                              "wall",         "cpu",       "peak_mb"};
    struct Row {
      int scale;
      nlohmann::json summary;
      std::map<std::string, double> median;
    };
    std::vector<Row> rows;
    for (int scale : o.scales) {
      const std::string corpus = o.work + "/corpus-x" + std::to_string(scale);
      EnsureCorpus(corpus, o.seconds * scale);
      std::map<std::string, std::vector<double>> values;
      nlohmann::json summary;
      for (int run = 0; run < o.runs; ++run) {
        const RunResult r = RunBuild(self, o, corpus, o.work + "/db-x" + std::to_string(scale));
        summary = r.summary;
        for (const char* key :
             {"pass1", "pass1_cpu", "codebook", "codebook_cpu", "pass2", "pass2_cpu"}) {
          values[key].push_back(r.summary.at(key).get<double>());
        }
        values["wall"].push_back(r.wall);
        values["cpu"].push_back(r.cpu);
        values["peak_mb"].push_back(r.peak_mb);
        std::fprintf(stderr, "x%d run %d: %.1f s wall, %.1f s CPU, %.0f MB peak\n", scale, run + 1,
                     r.wall, r.cpu, r.peak_mb);
      }
      Row row{scale, summary, {}};
      for (const std::string& m : metrics) row.median[m] = Median(values[m]);
      rows.push_back(row);
    }

    double load[3] = {0, 0, 0};
    ::getloadavg(load, 3);
    std::printf("\nchoreo index, %d threads, median of %d runs; load average %.1f at the end\n",
                o.threads, o.runs, load[0]);
    std::printf("(per pass: wall s / CPU s of all threads)\n\n");
    std::printf(
        "| scale | tracks | motion h | segments | shards | DB MB | pass 1 | codebook | pass 2 "
        "| wall s | CPU s | peak MB | wall / x1 | CPU / x1 | CPU s per motion h |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    const Row& base = rows.front();
    for (const Row& r : rows) {
      const auto& m = r.median;
      const double hours = r.summary["hours"].get<double>();
      std::printf(
          "| x%d | %d | %.2f | %d | %d | %.0f | %.1f / %.1f | %.1f / %.1f | %.1f / %.1f | %.1f "
          "| %.1f | %.0f | %.2f | %.2f | %.2f |\n",
          r.scale, r.summary["tracks"].get<int>(), hours, r.summary["segments"].get<int>(),
          r.summary["shards"].get<int>(), r.summary["bytes"].get<double>() / (1 << 20),
          m.at("pass1"), m.at("pass1_cpu"), m.at("codebook"), m.at("codebook_cpu"), m.at("pass2"),
          m.at("pass2_cpu"), m.at("wall"), m.at("cpu"), m.at("peak_mb"),
          m.at("wall") / base.median.at("wall"), m.at("cpu") / base.median.at("cpu"),
          m.at("cpu") / hours);
    }
    std::printf(
        "\ntargets for x1 (AIST++ size): wall <= 30 s, peak <= 4096 MB; cost linear in size.\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_index: %s\n", e.what());
    return 1;
  }
}
