#include "core/stats/kmeans.h"

#include <algorithm>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/stats/blocks.h"
#include "core/util/random.h"

namespace choreo::stats {
namespace {

// Centroids stored dimension-major (dim x clusters), so the distance loop runs across clusters
// and each distance sums its terms in dimension order, independent of vector width.
class NearestCentroid {
 public:
  NearestCentroid(const float* centroids, int clusters, int dim)
      : clusters_(static_cast<std::size_t>(clusters)),
        dim_(static_cast<std::size_t>(dim)),
        transposed_(clusters_ * dim_) {
    for (std::size_t k = 0; k < clusters_; ++k) {
      for (std::size_t d = 0; d < dim_; ++d)
        transposed_[d * clusters_ + k] = centroids[k * dim_ + d];
    }
  }

  // Label of the nearest centroid; `scratch` holds `clusters` floats.
  std::uint16_t Find(const float* row, float* scratch, float* distance) const {
    std::fill(scratch, scratch + clusters_, 0.0f);
    for (std::size_t d = 0; d < dim_; ++d) {
      const float x = row[d];
      const float* c = transposed_.data() + d * clusters_;
#pragma omp simd
      for (std::size_t k = 0; k < clusters_; ++k) {
        const float diff = x - c[k];
        scratch[k] += diff * diff;
      }
    }
    std::size_t best = 0;
    for (std::size_t k = 1; k < clusters_; ++k) {
      if (scratch[k] < scratch[best]) best = k;
    }
    *distance = scratch[best];
    return static_cast<std::uint16_t>(best);
  }

 private:
  std::size_t clusters_;
  std::size_t dim_;
  std::vector<float> transposed_;
};

float SquaredDistance(const float* a, const float* b, std::size_t dim) {
  float sum = 0.0f;
  for (std::size_t d = 0; d < dim; ++d) {
    const float diff = a[d] - b[d];
    sum += diff * diff;
  }
  return sum;
}

// k-means++ (Arthur & Vassilvitskii 2007): the first centre uniformly, each next one with
// probability proportional to the squared distance to the nearest centre chosen so far.
std::vector<float> SeedPlusPlus(const float* rows, std::size_t count, std::size_t dim,
                                std::size_t clusters, util::Random& rng) {
  std::vector<float> centroids(clusters * dim);
  std::vector<double> nearest(count, std::numeric_limits<double>::infinity());
  std::vector<double> block_sums(BlockCount(count), 0.0);
  std::size_t chosen = rng.Below(count);
  for (std::size_t k = 0; k < clusters; ++k) {
    float* centre = centroids.data() + k * dim;
    std::copy(rows + chosen * dim, rows + (chosen + 1) * dim, centre);
    if (k + 1 == clusters) break;
    ForEachBlock(count, kBlockRows, [&](std::size_t block, std::size_t begin, std::size_t end) {
      double sum = 0.0;
      for (std::size_t r = begin; r < end; ++r) {
        nearest[r] = std::min(nearest[r], double(SquaredDistance(rows + r * dim, centre, dim)));
        sum += nearest[r];
      }
      block_sums[block] = sum;
    });
    double total = 0.0;
    for (double s : block_sums) total += s;
    if (!(total > 0.0)) {  // every row sits on a centre already: no distance to weigh by
      chosen = rng.Below(count);
      continue;
    }
    const double target = rng.Uniform() * total;
    double cumulative = 0.0;
    std::size_t block = 0;
    while (block + 1 < block_sums.size() && cumulative + block_sums[block] <= target) {
      cumulative += block_sums[block++];
    }
    const std::size_t begin = block * kBlockRows, end = std::min(count, begin + kBlockRows);
    chosen = end - 1;
    while (chosen > begin && nearest[chosen] == 0.0) --chosen;  // rounding fallback: last weighted
    for (std::size_t r = begin; r < end; ++r) {
      cumulative += nearest[r];
      if (cumulative > target && nearest[r] > 0.0) {
        chosen = r;
        break;
      }
    }
  }
  return centroids;
}

// A Lloyd block's partial result, packed in doubles for BlockPartials: per-cluster coordinate
// sums (clusters x dim), per-cluster row counts, rows whose label changed, and the inertia.
// Counts below 2^53 are exact in a double.
struct LloydLayout {
  std::size_t clusters, dim;
  std::size_t width() const { return clusters * dim + clusters + 2; }
  std::size_t counts() const { return clusters * dim; }
  std::size_t changed() const { return counts() + clusters; }
  std::size_t inertia() const { return changed() + 1; }
};

// One Lloyd assignment: every row's nearest centroid into labels and distances, and each block's
// partial sums. `first` counts every row as changed.
std::vector<double> LloydAssign(const float* rows, std::size_t count, const LloydLayout& layout,
                                const NearestCentroid& nearest, bool first,
                                std::vector<std::uint16_t>* labels, std::vector<float>* distances) {
  const std::size_t d = layout.dim;
  return BlockPartials(
      count, layout.width(), [&](std::size_t, std::size_t begin, std::size_t end, double* p) {
        std::vector<float> scratch(layout.clusters);
        for (std::size_t r = begin; r < end; ++r) {
          const float* row = rows + r * d;
          const std::uint16_t label = nearest.Find(row, scratch.data(), &(*distances)[r]);
          if (label != (*labels)[r] || first) p[layout.changed()] += 1.0;
          (*labels)[r] = label;
          p[layout.inertia()] += (*distances)[r];
          p[layout.counts() + label] += 1.0;
          double* sum = p + std::size_t(label) * d;
          for (std::size_t c = 0; c < d; ++c) sum[c] += row[c];
        }
      });
}

// The blocks' partial results summed in block order (the same totals at any thread count).
struct LloydTotals {
  std::vector<double> sums;  // clusters x dim
  std::vector<std::uint64_t> counts;
  std::size_t changed = 0;
  double inertia = 0.0;
};

LloydTotals SumPartials(const std::vector<double>& partial, std::size_t blocks,
                        const LloydLayout& layout) {
  LloydTotals totals;
  totals.sums.assign(layout.clusters * layout.dim, 0.0);
  totals.counts.assign(layout.clusters, 0);
  for (std::size_t b = 0; b < blocks; ++b) {
    const double* p = partial.data() + b * layout.width();
    for (std::size_t i = 0; i < totals.sums.size(); ++i) totals.sums[i] += p[i];
    for (std::size_t k = 0; k < layout.clusters; ++k) {
      totals.counts[k] += std::uint64_t(p[layout.counts() + k]);
    }
    totals.changed += std::size_t(p[layout.changed()]);
    totals.inertia += p[layout.inertia()];
  }
  return totals;
}

// Each centroid becomes the mean of its rows; an empty cluster takes over the worst-served row
// (the first one on a tie), of all ranks.
void MoveCentroids(const float* rows, const LloydTotals& totals, const LloydLayout& layout,
                   std::vector<float>* distances, std::vector<float>* centroids) {
  const std::size_t d = layout.dim;
  const std::size_t first_empty =
      std::size_t(std::find(totals.counts.begin(), totals.counts.end(), 0) - totals.counts.begin());
  for (std::size_t k = 0; k < layout.clusters; ++k) {
    float* centre = centroids->data() + k * d;
    if (totals.counts[k] > 0) {
      for (std::size_t c = 0; c < d; ++c) {
        centre[c] = float(totals.sums[k * d + c] / double(totals.counts[k]));
      }
      continue;
    }
    if (k == first_empty) ShareRowsOfBlocks(distances);
    const std::size_t far = static_cast<std::size_t>(
        std::max_element(distances->begin(), distances->end()) - distances->begin());
    std::copy(rows + far * d, rows + (far + 1) * d, centre);
    (*distances)[far] = -1.0f;
  }
}

void CheckKMeans(std::size_t count, int dim, const KMeansSettings& settings) {
  Require(settings.clusters >= 1 && settings.clusters <= 65536, ErrorKind::kInvalidInput,
          "k-means: clusters " + std::to_string(settings.clusters) + " outside 1..65536");
  Require(settings.max_iterations >= 1, ErrorKind::kInvalidInput,
          "k-means: max_iterations must be at least 1");
  Require(dim >= 1, ErrorKind::kInvalidInput, "k-means: dimension must be at least 1");
  Require(count >= static_cast<std::size_t>(settings.clusters), ErrorKind::kInvalidInput,
          "k-means: " + std::to_string(count) + " rows cannot make " +
              std::to_string(settings.clusters) + " clusters");
}

}  // namespace

void AssignNearest(const float* centroids, int clusters, int dim, const float* rows,
                   std::size_t count, std::uint16_t* labels, float* distances) {
  const NearestCentroid nearest(centroids, clusters, dim);
  const std::size_t d = static_cast<std::size_t>(dim);
  ForEachBlock(count, kBlockRows, [&](std::size_t, std::size_t begin, std::size_t end) {
    std::vector<float> scratch(static_cast<std::size_t>(clusters));
    for (std::size_t r = begin; r < end; ++r) {
      float distance;
      labels[r] = nearest.Find(rows + r * d, scratch.data(), &distance);
      if (distances) distances[r] = distance;
    }
  });
}

KMeans FitKMeans(const float* rows, std::size_t count, int dim, const KMeansSettings& settings) {
  CheckKMeans(count, dim, settings);
  const LloydLayout layout{static_cast<std::size_t>(settings.clusters),
                           static_cast<std::size_t>(dim)};
  util::Random rng(settings.seed);
  KMeans result;
  result.dim = dim;
  result.clusters = settings.clusters;
  RankPhase phase("km seed");
  result.centroids = SeedPlusPlus(rows, count, layout.dim, layout.clusters, rng);
  phase.Next("km lloyd");

  std::vector<std::uint16_t> labels(count, 0);
  std::vector<float> distances(count, 0.0f);
  for (int iteration = 0; iteration < settings.max_iterations; ++iteration) {
    const NearestCentroid nearest(result.centroids.data(), settings.clusters, dim);
    const LloydTotals totals =
        SumPartials(LloydAssign(rows, count, layout, nearest, iteration == 0, &labels, &distances),
                    BlockCount(count), layout);
    result.iterations = iteration + 1;
    result.inertia = totals.inertia;
    if (totals.changed == 0) {  // the centroids are already the means of this assignment
      result.converged = true;
      break;
    }
    MoveCentroids(rows, totals, layout, &distances, &result.centroids);
  }
  return result;
}

}  // namespace choreo::stats
