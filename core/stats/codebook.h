// The music codebook of the paper (Sec. III-B): z-score each of the 34 per-frame features, project
// onto D principal axes, and cluster with k-means into K labels. The indexer fits it on the whole
// corpus; the search labels a new song's frames with the stored one.
// Contract between indexer/ (fits, stores) and search/ (labels); implemented in core/stats/.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace choreo::stats {

struct CodebookSettings {
  int pca_dim = 16;              // D, 1..feature_dim
  int clusters = 32;             // K, 2..65535
  std::uint64_t seed = 0;        // k-means++ seeding
  int max_iterations = 100;      // Lloyd iterations at most
  std::size_t sample_limit = 0;  // fit on at most this many frames (a seeded sample); 0 = all
};

struct Codebook {
  int feature_dim = 0;
  int pca_dim = 0;
  int clusters = 0;
  std::vector<float> feature_mean;   // feature_dim
  std::vector<float> feature_scale;  // feature_dim: 1 / standard deviation (0 for a constant)
  std::vector<float> components;     // pca_dim x feature_dim, rows are principal axes
  std::vector<float> centroids;      // clusters x pca_dim

  // Throws Error(kInvalidInput) if the sizes disagree or a value is not finite.
  void Validate() const;
};

// What a fit did, for summaries and logs.
struct CodebookFitReport {
  std::size_t frames_used = 0;  // all frames, or the sample size
  int iterations = 0;           // Lloyd iterations run
  bool converged = false;       // the last iteration changed no label
  double inertia = 0.0;         // k-means sum of squared distances, in PCA space
};

// Fits the codebook on `count` frames of `feature_dim` values (frame-major). Deterministic for a
// seed at any thread count.
Codebook FitCodebook(const float* frames, std::size_t count, int feature_dim,
                     const CodebookSettings& settings, CodebookFitReport* report = nullptr);

// Nearest-centroid label of each frame (frame-major input of codebook.feature_dim values).
void LabelFrames(const Codebook& codebook, const float* frames, std::size_t count,
                 std::uint16_t* labels_out);

// Label PDF: histogram of `labels` over `clusters` bins plus `epsilon` per bin, normalised.
// The additive epsilon keeps every bin non-zero so that KL divergence is finite.
std::vector<float> LabelPdf(const std::uint16_t* labels, std::size_t count, int clusters,
                            double epsilon);

// Symmetric KL divergence (Eq. 1): KL(p||q) + KL(q||p) over `bins` strictly positive bins.
double SymmetricKl(const float* p, const float* q, int bins);

}  // namespace choreo::stats
