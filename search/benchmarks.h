// Measurements shared by bench/search_bench.cpp and `choreo bench`: the same code times the
// same things in both, so the engineering table and the user's table agree. Medians of runs.
#pragma once

#include <string>
#include <vector>

#include "core/util/median.h"
#include "search/batch.h"
#include "search/generator.h"
#include "search/retriever.h"
#include "search/synthetic_pdfs.h"

namespace choreo::search {

using util::Median;

struct RetrievalMeasurement {
  std::size_t pieces = 0;
  int queries = 0;
  double build_seconds = 0.0;  // the FLANN index
  double exact_seconds = 0.0;  // median per query
  double flann_seconds = 0.0;
  double recall_at_10 = 0.0;  // mean over the queries
  double Speedup() const { return flann_seconds > 0 ? exact_seconds / flann_seconds : 0.0; }
};

// FLANN against the exact scan on `pieces` synthetic PDFs, with held-out queries.
RetrievalMeasurement MeasureRetrieval(std::size_t pieces, int queries,
                                      const SyntheticPdfSettings& pdfs,
                                      const RetrieverSettings& settings = {});

struct LatencyMeasurement {
  PhaseTimings median;          // each phase's median, wall clock
  PhaseTimings cpu;             // each phase's median, CPU seconds
  double after_analysis = 0.0;  // median of the totals without analysis, wall clock
  double cpu_after_analysis = 0.0;
  int candidates = 0;
  int beat_intervals = 0;
  int frames = 0;
};

// Generates `song` `runs` times (after one warm-up) and writes it to `output` each time.
LatencyMeasurement MeasureLatency(const Generator& generator, const std::string& song,
                                  const std::string& output, const GenerateSettings& settings,
                                  int runs);

// Songs per second of RunBatch over `jobs` (every song generated, none skipped), median of runs.
double MeasureBatch(const Generator& generator, const std::vector<BatchJob>& jobs,
                    const GenerateSettings& settings, int runs, int* failed = nullptr);

}  // namespace choreo::search
