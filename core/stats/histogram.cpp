#include "core/stats/histogram.h"

#include <string>

#include "core/error.h"
#include "core/stats/codebook.h"

namespace choreo::stats {

void AccumulateLabelCounts(const std::uint16_t* labels, std::size_t count, int clusters,
                           float* counts) {
  for (std::size_t i = 0; i < count; ++i) {
    Require(labels[i] < clusters, ErrorKind::kInvalidInput, [&] {
      return "label " + std::to_string(labels[i]) + " outside 0.." + std::to_string(clusters - 1);
    });
    counts[labels[i]] += 1.0f;
  }
}

std::vector<float> PdfFromCounts(const float* counts, int clusters, double epsilon) {
  Require(clusters >= 1, ErrorKind::kInvalidInput, "label PDF: no bins");
  Require(epsilon >= 0.0, ErrorKind::kInvalidInput, "label PDF: epsilon must not be negative");
  double total = 0.0;
  for (int k = 0; k < clusters; ++k) total += double(counts[k]) + epsilon;
  std::vector<float> pdf(static_cast<std::size_t>(clusters));
  for (int k = 0; k < clusters; ++k) {
    pdf[k] = total > 0.0 ? float((double(counts[k]) + epsilon) / total) : 1.0f / float(clusters);
  }
  return pdf;
}

std::vector<float> LabelPdf(const std::uint16_t* labels, std::size_t count, int clusters,
                            double epsilon) {
  Require(clusters >= 1, ErrorKind::kInvalidInput, "label PDF: no bins");
  std::vector<float> counts(static_cast<std::size_t>(clusters), 0.0f);
  AccumulateLabelCounts(labels, count, clusters, counts.data());
  return PdfFromCounts(counts.data(), clusters, epsilon);
}

}  // namespace choreo::stats
