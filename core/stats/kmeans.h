// k-means clustering: k-means++ seeding from a seeded generator, then Lloyd iterations. Each
// iteration assigns rows in parallel over fixed blocks and reduces the per-block sums in block
// order, so the centroids are bit-identical at any thread count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace choreo::stats {

struct KMeansSettings {
  int clusters = 32;         // K, 1..65536 (labels are 16-bit)
  std::uint64_t seed = 0;    // k-means++ seeding
  int max_iterations = 100;  // Lloyd iterations at most, >= 1
};

struct KMeans {
  int dim = 0;
  int clusters = 0;
  std::vector<float> centroids;  // clusters x dim
  int iterations = 0;            // Lloyd iterations run
  bool converged = false;        // an iteration changed no assignment
  double inertia = 0.0;          // sum of squared distances to the nearest centroid
};

// Clusters `count` rows of `dim` values (row-major). Requires count >= clusters. A cluster that
// empties is re-seeded with the row farthest from its centroid.
KMeans FitKMeans(const float* rows, std::size_t count, int dim, const KMeansSettings& settings);

// Nearest centroid of each row by squared Euclidean distance, computed in float (the lowest
// index wins a tie). `distances`, if not null, receives the squared distance.
void AssignNearest(const float* centroids, int clusters, int dim, const float* rows,
                   std::size_t count, std::uint16_t* labels, float* distances = nullptr);

}  // namespace choreo::stats
