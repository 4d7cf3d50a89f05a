// Synthetic label PDFs for retrieval tests and benchmarks at sizes no real corpus has
// (10^5-10^6 music pieces): pieces of a few styles, each style a sparse Dirichlet centre, each
// piece a Dirichlet draw around its style's centre, smoothed like the indexer's PDFs.
// Deterministic for a seed (own gamma code over util::Random).
#pragma once

#include <cstdint>
#include <vector>

namespace choreo::search {

struct SyntheticPdfSettings {
  int bins = 32;              // K, >= 2
  int styles = 10;            // >= 1
  double style_alpha = 0.3;   // Dirichlet of the style centres: small = few dominant bins
  double concentration = 60;  // pieces around their centre: large = tight styles
  double epsilon = 1e-3;      // additive smoothing per bin before normalising
  std::uint64_t seed = 1;
};

struct SyntheticPdfs {
  int bins = 0;
  std::vector<float> pdfs;  // count x bins
  std::vector<int> styles;  // count: the style of each piece
};

// `count` pieces; style i % styles for piece i. A second call with another `draw` gives new
// pieces of the same styles (held-out queries).
SyntheticPdfs MakeSyntheticPdfs(std::size_t count, const SyntheticPdfSettings& settings,
                                std::uint64_t draw = 0);

}  // namespace choreo::search
