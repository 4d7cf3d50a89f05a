// choreo bench [--quick] [--json OUT] [-o WORKDIR] [-j N]: the end-to-end throughput suite, on
// data it synthesises, for users to run on their own hardware (docs/search.md):
//   analysis real-time factor, index rate, generation latency per phase, batch songs per
//   second, retrieval queries per second and recall@10; then the synthetic dances' realism.
// choreo bench --quality [--db DB [--corpus DIR]] [--songs DIR] [--quick] ...: the quality suite
// instead (bench/quality/quality_suite.h, docs/eval.md).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/quality/quality_report.h"
#include "bench/quality/quality_suite.h"
#include "bench/quality/shared_folder.h"
#include "cli/command.h"
#include "cli/progress_bar.h"
#include "cli/scale_bench.h"
#include "core/error.h"
#include "core/parallel.h"
#include "core/util/timing.h"
#include "indexer/index_builder.h"
#include "search/benchmarks.h"
#include "storage/audio_file.h"
#include "storage/file_util.h"
#include "synth/corpus_writer.h"
#include "synth/realism.h"

namespace choreo::cli {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using util::Clock;
using util::Since;

struct BenchOptions {
  bool quick = false;
  std::string json;
  std::string workdir = "choreo-bench";
  bool scale = false;  // index and batch under mpirun, and the model (cli/scale_bench.h)
  int runs = 3;
  bool quality = false;  // the quality suite; its own inputs:
  std::string database, corpus, songs;
};

struct Row {
  std::string what;
  double value;
  std::string unit;
  std::string note;
};

// The printed rows and the JSON report, filled section by section.
struct Report {
  std::vector<Row> rows;
  json j;
};

// The data: a synthetic corpus in the AIST++ layout, its songs and the one the latency runs on.
struct BenchCorpus {
  synth::SyntheticCorpusSettings settings;
  synth::SyntheticCorpusSummary made;
  std::vector<std::string> songs;
  std::string test_song;
};

BenchCorpus SynthesiseCorpus(bool quick, const fs::path& work, ProgressSink& progress) {
  BenchCorpus c;
  synth::SyntheticCorpusSettings& corpus = c.settings;
  corpus.plan.songs = quick ? 10 : 30;
  corpus.plan.dances_per_song = quick ? 4 : 12;
  corpus.plan.seconds = quick ? 20.0 : 30.0;
  corpus.replace_other_settings = true;  // the work folder is the benchmark's own
  std::printf("synthesising %d songs and %d dances of %.0f s in %s ...\n", corpus.plan.songs,
              corpus.plan.songs * corpus.plan.dances_per_song, corpus.plan.seconds,
              (work / "corpus").string().c_str());
  std::fflush(stdout);
  c.made = synth::WriteSyntheticCorpus((work / "corpus").string(), corpus, progress);
  const json manifest = json::parse(std::ifstream(work / "corpus" / "synth.json"));
  for (const json& m : manifest["music"]) {
    c.songs.push_back((work / "corpus" / m["file"].get<std::string>()).string());
    if (c.test_song.empty() && m["split"] == "test") c.test_song = c.songs.back();
  }
  if (c.test_song.empty()) c.test_song = c.songs.front();
  return c;
}

// Analysis, one thread: seconds of audio per second of analysis.
void BenchAnalysis(const BenchCorpus& c, Report* r) {
  ThreadLimit one(1);
  const auto start = Clock::now();
  for (const std::string& song : c.songs) storage::AnalyzeAudioFile(song);
  const double rtf = c.made.music_seconds / Since(start);
  r->rows.push_back({"music analysis (1 thread)", rtf, "x real time", "decode to beats"});
  r->j["analysis_real_time_factor"] = rtf;
}

// Indexing, all threads.
void BenchIndexing(const fs::path& work, ProgressSink& progress, Report* r) {
  indexer::IndexSettings index;
  index.corpus.corpus = (work / "corpus").string();
  index.output = (work / "db").string();
  index.use_cache = false;
  const auto start = Clock::now();
  const indexer::IndexSummary s = indexer::BuildDatabase(index, progress);
  const double seconds = Since(start);
  char note[64];
  std::snprintf(note, sizeof note, "%d tracks in %.2f s", s.tracks, seconds);
  r->rows.push_back({"indexing", 3600.0 * s.motion_hours / seconds, "s of motion per s", note});
  r->j["index"] = {{"seconds", seconds},
                   {"tracks", s.tracks},
                   {"motion_hours", s.motion_hours},
                   {"tracks_per_second", s.tracks / seconds}};
}

// Generation of one song, one thread.
void BenchLatency(const search::Generator& generator, const BenchCorpus& c, const fs::path& work,
                  const search::GenerateSettings& settings, int runs, Report* r) {
  ThreadLimit one(1);
  const double song_seconds = c.settings.plan.seconds;
  const search::LatencyMeasurement m = search::MeasureLatency(
      generator, c.test_song, (work / "out" / "latency.pkl").string(), settings, runs);
  const search::PhaseTimings& t = m.median;
  const std::string song = std::to_string(int(song_seconds)) + " s song, " +
                           std::to_string(m.candidates) + " candidates";
  const std::pair<const char*, double> phases[] = {
      {"  analysis", t.analysis},   {"  retrieval", t.retrieval},
      {"  kernel", t.kernel},       {"  dp", t.dp},
      {"  synthesis", t.synthesis}, {"  writing", t.writing}};
  r->rows.push_back({"generation after analysis (1 thread)", 1e3 * m.after_analysis, "ms", song});
  for (const auto& [name, seconds] : phases) r->rows.push_back({name, 1e3 * seconds, "ms", ""});
  r->j["latency"] = {{"song_seconds", song_seconds},
                     {"candidates", m.candidates},
                     {"after_analysis", m.after_analysis},
                     {"analysis", t.analysis},
                     {"retrieval", t.retrieval},
                     {"kernel", t.kernel},
                     {"dp", t.dp},
                     {"synthesis", t.synthesis},
                     {"writing", t.writing}};
}

// Batch over every song of the corpus, all threads.
void BenchBatch(const search::Generator& generator, const std::vector<std::string>& songs,
                const fs::path& work, const search::GenerateSettings& settings, bool quick,
                int threads, Report* r) {
  const std::vector<search::BatchJob> jobs =
      search::PlanBatch(songs, (work / "out" / "batch").string(), "pkl");
  int failed = 0;
  const double rate = search::MeasureBatch(generator, jobs, settings, quick ? 1 : 3, &failed);
  r->rows.push_back({"batch generation", rate, "songs per s",
                     std::to_string(songs.size()) + " songs, " + std::to_string(threads) +
                         " threads" + (failed ? ", " + std::to_string(failed) + " failed" : "")});
  r->j["batch"] = {{"songs", songs.size()}, {"songs_per_second", rate}, {"failed", failed}};
}

// Retrieval on synthetic PDFs, one thread.
void BenchRetrieval(bool quick, Report* r) {
  ThreadLimit one(1);
  search::SyntheticPdfSettings pdfs;
  pdfs.styles = 100;
  const std::size_t pieces = quick ? 10000 : 100000;
  const search::RetrievalMeasurement m = search::MeasureRetrieval(pieces, 100, pdfs);
  const std::string n = std::to_string(pieces) + " pieces";
  r->rows.push_back({"retrieval, exact scan", 1.0 / m.exact_seconds, "queries per s", n});
  r->rows.push_back({"retrieval, FLANN", 1.0 / m.flann_seconds, "queries per s", n});
  r->rows.push_back({"  recall@10 of FLANN", m.recall_at_10, "", "against the exact scan"});
  r->j["retrieval"] = {{"pieces", pieces},
                       {"exact_queries_per_second", 1.0 / m.exact_seconds},
                       {"flann_queries_per_second", 1.0 / m.flann_seconds},
                       {"recall_at_10", m.recall_at_10},
                       {"build_seconds", m.build_seconds}};
}

void PrintRows(const std::vector<Row>& rows) {
  std::printf("\n%-40s %12s  %-20s %s\n", "choreo bench", "value", "unit", "");
  for (const Row& r : rows) {
    std::printf("%-40s %12.4g  %-20s %s\n", r.what.c_str(), r.value, r.unit.c_str(),
                r.note.c_str());
  }
}

void RunBench(const BenchOptions& o, int threads, ProgressSink& progress) {
  const fs::path work = o.workdir;
  fs::remove_all(work / "corpus");
  fs::remove_all(work / "db");
  fs::remove_all(work / "out");
  fs::create_directories(work);
  Report report;
  report.j = {{"threads", threads}, {"quick", o.quick}};

  const BenchCorpus corpus = SynthesiseCorpus(o.quick, work, progress);
  BenchAnalysis(corpus, &report);
  BenchIndexing(work, progress, &report);
  auto database = std::make_shared<const storage::DatabaseIndex>(
      storage::ReadDatabaseIndex((work / "db").string()));
  const search::Generator generator(database);
  const search::GenerateSettings settings;
  BenchLatency(generator, corpus, work, settings, o.quick ? 3 : 5, &report);
  BenchBatch(generator, corpus.songs, work, settings, o.quick, threads, &report);
  BenchRetrieval(o.quick, &report);

  PrintRows(report.rows);
  // How the synthetic dances move against real ones.
  synth::PrintRealismSection(synth::RealMotionFolder(bench::SharedFolder()), o.quick, stdout);
  if (!o.json.empty()) {
    storage::WriteFileAtomically(o.json, report.j.dump(2) + "\n");
    std::printf("json: %s\n", o.json.c_str());
  }
}

void RunQualityBench(const BenchOptions& o, ProgressSink& progress) {
  bench::QualitySettings settings;
  settings.workdir = o.workdir;
  settings.quick = o.quick;
  settings.database = o.database;
  settings.corpus = o.corpus;
  settings.songs = o.songs;
  if (!o.json.empty()) storage::EnsureParentFolder(o.json);
  const bench::QualityResult result = bench::RunQualitySuite(settings, progress);
  std::printf("\n%s", bench::QualityTable(result).c_str());
  if (!o.json.empty()) {
    storage::WriteFileAtomically(o.json, bench::QualityJson(result).dump(2) + "\n");
    std::printf("json: %s\n", o.json.c_str());
  }
}

void SetupBench(CLI::App* command) {
  auto common = AddCommonOptions(command);
  auto options = std::make_shared<BenchOptions>();
  command->add_flag("--quick", options->quick, "A smaller, faster suite (about a minute)");
  command->add_option("--json", options->json, "Also write every figure to this JSON file");
  command->add_option("-o,--output", options->workdir, "Work folder for the synthetic data")
      ->capture_default_str();
  command->add_flag("--scale", options->scale,
                    "index and batch at 1 and 2 MPI ranks against one process at -j 2, and a "
                    "model of 16-256 ranks (docs/scale.md)");
  command->add_option("--runs", options->runs, "With --scale: runs of each configuration (median)")
      ->check(CLI::Range(1, 99))
      ->capture_default_str();
  CLI::Option* quality = command->add_flag(
      "--quality", options->quality,
      "The quality suite: dances for held-out and real songs, scored against the database's own "
      "(docs/eval.md)");
  command
      ->add_option("--db", options->database, "With --quality: this database, not a synthetic one")
      ->needs(quality);
  command
      ->add_option("--corpus", options->corpus,
                   "With --quality --db: the AIST++-layout corpus of its test split (default: the "
                   "one the database was indexed from)")
      ->needs(quality);
  command
      ->add_option("--songs", options->songs,
                   "With --quality: a folder of real songs (default: ../shared/data/music "
                   "without the click tracks)")
      ->needs(quality);
  command->callback([common, options] {
    CommandScope scope(*common);
    ProgressBar bar(!common->quiet);
    if (options->scale) {
      RunScaleBench({options->workdir, options->quick, options->runs, options->json});
    } else if (options->quality) {
      RunQualityBench(*options, bar);
    } else {
      RunBench(*options, scope.threads(), bar);
    }
  });
}

}  // namespace

CHOREO_REGISTER_COMMAND("bench", "Measure throughput on this machine (synthetic data)", 90,
                        SetupBench);

}  // namespace choreo::cli
