// FitCodebook chains the three fits of the paper's codebook (z-score, PCA, k-means); LabelFrames
// applies the stored result. Both project through the same float code, so the labels of the
// frames the codebook was fitted on are exactly the k-means assignment.
#include "core/stats/codebook.h"

#include <cmath>
#include <string>

#include "core/error.h"
#include "core/stats/blocks.h"
#include "core/stats/kmeans.h"
#include "core/stats/pca.h"
#include "core/stats/zscore.h"
#include "core/util/random.h"

namespace choreo::stats {
namespace {

void RequireFinite(const std::vector<float>& values, const char* what) {
  for (float v : values) {
    Require(std::isfinite(v), ErrorKind::kInvalidInput,
            [&] { return std::string("codebook: ") + what + " holds a value that is not finite"; });
  }
}

// z-score then project `count` frames to codebook.pca_dim values each.
std::vector<float> ProjectFrames(const Codebook& codebook, const float* frames, std::size_t count) {
  const std::size_t fd = static_cast<std::size_t>(codebook.feature_dim);
  const std::size_t pd = static_cast<std::size_t>(codebook.pca_dim);
  std::vector<float> projected(count * pd);
  ForEachBlock(count, kBlockRows, [&](std::size_t, std::size_t begin, std::size_t end) {
    std::vector<float> z((end - begin) * fd);
    ApplyZScore(codebook.feature_mean.data(), codebook.feature_scale.data(), codebook.feature_dim,
                frames + begin * fd, end - begin, z.data());
    Project(codebook.components.data(), codebook.pca_dim, codebook.feature_dim, z.data(),
            end - begin, projected.data() + begin * pd);
  });
  return projected;
}

// A seeded uniform sample of `wanted` of `count` row indices, ascending (Knuth's selection
// sampling, Algorithm S: row i is taken with probability still-wanted / still-left).
std::vector<std::size_t> SampleRows(std::size_t count, std::size_t wanted, std::uint64_t seed) {
  util::Random rng(seed ^ 0x9e3779b97f4a7c15ull);
  std::vector<std::size_t> picked;
  picked.reserve(wanted);
  for (std::size_t i = 0; i < count && picked.size() < wanted; ++i) {
    const std::size_t left = count - i, still = wanted - picked.size();
    if (rng.Below(left) < still) picked.push_back(i);
  }
  return picked;
}

}  // namespace

void Codebook::Validate() const {
  const auto fail = [](const std::string& what) {
    throw Error(ErrorKind::kInvalidInput, "codebook: " + what);
  };
  if (feature_dim < 1) fail("feature dimension must be positive");
  if (pca_dim < 1 || pca_dim > feature_dim) {
    fail("PCA dimension " + std::to_string(pca_dim) + " outside 1.." + std::to_string(feature_dim));
  }
  if (clusters < 1 || clusters > 65536)
    fail("clusters " + std::to_string(clusters) + " outside 1..65536");
  const std::size_t fd = std::size_t(feature_dim), pd = std::size_t(pca_dim);
  if (feature_mean.size() != fd || feature_scale.size() != fd)
    fail("feature mean/scale size mismatch");
  if (components.size() != pd * fd) fail("components size mismatch");
  if (centroids.size() != std::size_t(clusters) * pd) fail("centroids size mismatch");
  RequireFinite(feature_mean, "feature_mean");
  RequireFinite(feature_scale, "feature_scale");
  RequireFinite(components, "components");
  RequireFinite(centroids, "centroids");
}

Codebook FitCodebook(const float* frames, std::size_t count, int feature_dim,
                     const CodebookSettings& settings, CodebookFitReport* report) {
  Require(feature_dim >= 1, ErrorKind::kInvalidInput,
          "codebook: feature dimension must be positive");
  Require(settings.pca_dim >= 1 && settings.pca_dim <= feature_dim, ErrorKind::kInvalidInput,
          "codebook: PCA dimension " + std::to_string(settings.pca_dim) + " outside 1.." +
              std::to_string(feature_dim));
  Require(settings.clusters >= 2 && settings.clusters <= 65535, ErrorKind::kInvalidInput,
          "codebook: clusters " + std::to_string(settings.clusters) + " outside 2..65535");
  const std::size_t fd = static_cast<std::size_t>(feature_dim);
  for (std::size_t i = 0; i < count * fd; ++i) {
    Require(std::isfinite(frames[i]), ErrorKind::kInvalidInput, [&] {
      return "codebook: frame " + std::to_string(i / fd) + " holds a value that is not finite";
    });
  }

  RankPhase phase("cb sample");
  // The frames to fit on: all, or a seeded sample.
  std::vector<float> sample;
  const float* fit_frames = frames;
  std::size_t fit_count = count;
  if (settings.sample_limit > 0 && count > settings.sample_limit) {
    const std::vector<std::size_t> rows = SampleRows(count, settings.sample_limit, settings.seed);
    sample.resize(rows.size() * fd);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      std::copy(frames + rows[i] * fd, frames + (rows[i] + 1) * fd, sample.data() + i * fd);
    }
    fit_frames = sample.data();
    fit_count = rows.size();
  }
  Require(fit_count >= static_cast<std::size_t>(settings.clusters), ErrorKind::kInvalidInput,
          "codebook: " + std::to_string(fit_count) + " frames cannot make " +
              std::to_string(settings.clusters) + " clusters");

  Codebook codebook;
  codebook.feature_dim = feature_dim;
  codebook.pca_dim = settings.pca_dim;
  codebook.clusters = settings.clusters;
  phase.Next("cb z-score");
  const ZScore z = FitZScore(fit_frames, fit_count, feature_dim);
  codebook.feature_mean.assign(z.mean.begin(), z.mean.end());
  codebook.feature_scale.assign(z.scale.begin(), z.scale.end());

  std::vector<float> normalised(fit_count * fd);
  ForEachBlock(fit_count, kBlockRows, [&](std::size_t, std::size_t begin, std::size_t end) {
    ApplyZScore(codebook.feature_mean.data(), codebook.feature_scale.data(), feature_dim,
                fit_frames + begin * fd, end - begin, normalised.data() + begin * fd);
  });
  phase.Next("cb pca");
  const Pca pca = FitPca(normalised.data(), fit_count, feature_dim, settings.pca_dim);
  normalised = {};
  codebook.components.assign(pca.components.begin(), pca.components.end());

  phase.Next("cb project");
  const std::vector<float> projected = ProjectFrames(codebook, fit_frames, fit_count);
  phase.Next("cb k-means");
  KMeansSettings kmeans_settings;
  kmeans_settings.clusters = settings.clusters;
  kmeans_settings.seed = settings.seed;
  kmeans_settings.max_iterations = settings.max_iterations;
  const KMeans kmeans = FitKMeans(projected.data(), fit_count, settings.pca_dim, kmeans_settings);
  codebook.centroids = kmeans.centroids;
  codebook.Validate();
  if (report) {
    report->frames_used = fit_count;
    report->iterations = kmeans.iterations;
    report->converged = kmeans.converged;
    report->inertia = kmeans.inertia;
  }
  return codebook;
}

void LabelFrames(const Codebook& codebook, const float* frames, std::size_t count,
                 std::uint16_t* labels_out) {
  codebook.Validate();
  const std::vector<float> projected = ProjectFrames(codebook, frames, count);
  AssignNearest(codebook.centroids.data(), codebook.clusters, codebook.pca_dim, projected.data(),
                count, labels_out);
}

}  // namespace choreo::stats
