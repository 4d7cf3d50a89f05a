// Label histograms and label PDFs (the paper's P and Q, Sec. III-C).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace choreo::stats {

// Adds the count of each label in `labels` to `counts` (`clusters` bins). Throws
// Error(kInvalidInput) for a label >= clusters.
void AccumulateLabelCounts(const std::uint16_t* labels, std::size_t count, int clusters,
                           float* counts);

// Normalises `counts` (`clusters` bins) after adding `epsilon` to every bin; epsilon > 0 keeps
// every bin strictly positive. All-zero counts with epsilon 0 give the uniform PDF.
std::vector<float> PdfFromCounts(const float* counts, int clusters, double epsilon);

}  // namespace choreo::stats
