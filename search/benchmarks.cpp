#include "search/benchmarks.h"

#include <algorithm>
#include <chrono>
#include <memory>

#include "core/progress.h"
#include "core/util/timing.h"

namespace choreo::search {
namespace {

using util::Clock;
using util::Since;

}  // namespace

RetrievalMeasurement MeasureRetrieval(std::size_t pieces, int queries,
                                      const SyntheticPdfSettings& pdfs,
                                      const RetrieverSettings& settings) {
  RetrievalMeasurement m;
  m.pieces = pieces;
  m.queries = queries;
  const SyntheticPdfs db = MakeSyntheticPdfs(pieces, pdfs);
  const SyntheticPdfs held_out = MakeSyntheticPdfs(std::size_t(queries), pdfs, /*draw=*/9);
  auto table = std::make_shared<const PdfTable>(db.pdfs, db.bins);
  auto start = Clock::now();
  const FlannRetriever flann(table, settings);
  m.build_seconds = Since(start);
  const ExactRetriever exact(table);
  std::vector<double> exact_times, flann_times;
  double recall = 0.0;
  for (int q = 0; q < queries; ++q) {
    const float* query = held_out.pdfs.data() + std::size_t(q) * db.bins;
    start = Clock::now();
    const std::vector<Neighbor> truth = exact.Query(query, 10);
    exact_times.push_back(Since(start));
    start = Clock::now();
    const std::vector<Neighbor> found = flann.Query(query, 10);
    flann_times.push_back(Since(start));
    recall += Recall(found, truth);
  }
  m.exact_seconds = Median(exact_times);
  m.flann_seconds = Median(flann_times);
  m.recall_at_10 = queries > 0 ? recall / queries : 0.0;
  return m;
}

LatencyMeasurement MeasureLatency(const Generator& generator, const std::string& song,
                                  const std::string& output, const GenerateSettings& settings,
                                  int runs) {
  std::vector<double> phases[6], cpu[6], after, cpu_after;
  LatencyMeasurement m;
  for (int r = 0; r <= runs; ++r) {
    Generation g = generator.GenerateForFile(song, settings);
    WriteGeneration(output, song, settings, &g, generator);
    if (r == 0) continue;  // warm-up: the track cache and the page cache
    const PhaseTimings& t = g.timings;
    const PhaseTimings& c = g.cpu_timings;
    const double values[6] = {t.analysis, t.retrieval, t.kernel, t.dp, t.synthesis, t.writing};
    const double cpus[6] = {c.analysis, c.retrieval, c.kernel, c.dp, c.synthesis, c.writing};
    for (int p = 0; p < 6; ++p) {
      phases[p].push_back(values[p]);
      cpu[p].push_back(cpus[p]);
    }
    after.push_back(t.Total() - t.analysis);
    cpu_after.push_back(c.Total() - c.analysis);
    m.candidates = g.pool.size();
    m.beat_intervals = static_cast<int>(g.dance.segments.size());
    m.frames = g.dance.motion.FrameCount();
  }
  m.median = {Median(phases[0]), Median(phases[1]), Median(phases[2]),
              Median(phases[3]), Median(phases[4]), Median(phases[5])};
  m.after_analysis = Median(after);
  m.cpu = {Median(cpu[0]), Median(cpu[1]), Median(cpu[2]),
           Median(cpu[3]), Median(cpu[4]), Median(cpu[5])};
  m.cpu_after_analysis = Median(cpu_after);
  return m;
}

double MeasureBatch(const Generator& generator, const std::vector<BatchJob>& jobs,
                    const GenerateSettings& settings, int runs, int* failed) {
  BatchSettings batch;
  batch.generate = settings;
  batch.skip_finished = false;
  NullProgress progress;
  std::vector<double> rates;
  int worst = 0;
  for (int r = 0; r < std::max(1, runs); ++r) {
    const BatchSummary s = RunBatch(generator, jobs, batch, progress);
    worst = std::max(worst, s.failed);
    rates.push_back(s.SongsPerSecond());
  }
  if (failed) *failed = worst;
  return Median(rates);
}

}  // namespace choreo::search
