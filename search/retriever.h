// Retriever (docs/architecture.md, Generation step 1): the n music pieces whose label PDFs are
// closest to a song's PDF by symmetric KL divergence (Eq. 1 of the paper).
//
// Two implementations behind one interface (hnswlib style: an exact baseline beside the index):
//   ExactRetriever  scans every piece (logs precomputed, SIMD over bins): the reference.
//   FlannRetriever  embeds each PDF by its square roots (Hellinger embedding: the L2 distance of
//                   sqrt-PDFs approximates symmetric KL locally, sym-KL ~ 4 H^2), finds the
//                   `rerank` nearest in a FLANN hierarchical k-means tree, and re-ranks them by
//                   the exact symmetric KL. Recall against the exact scan is tested and benched.
// Both return neighbours sorted by (distance, index), with distances computed by the same code,
// so their answers compare element by element.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace choreo::search {

struct RetrieverSettings {
  enum class Kind { kAuto, kExact, kFlann };
  Kind kind = Kind::kAuto;
  // kAuto builds a FLANN index from this many pieces on (below it the exact scan is faster).
  std::size_t flann_min_pieces = 20000;  // >= 1
  int branching = 32;                    // k-means tree branching factor, 2..1024
  int iterations = 7;                    // k-means iterations per tree node, >= 1
  int checks = 1024;       // PDFs compared per query, >= 1 (more: higher recall, slower)
  int rerank = 64;         // approximate neighbours re-ranked exactly (at least n), >= 1
  std::uint32_t seed = 0;  // the k-means++ centres of the tree

  void Validate() const;  // Error(kUsage) naming the setting
};

const char* ToString(RetrieverSettings::Kind kind);

struct Neighbor {
  int index = -1;         // row of the PDF table
  double distance = 0.0;  // symmetric KL
};

// PDFs as one table: `count` rows of `bins` strictly positive values summing to 1.
class PdfTable {
 public:
  PdfTable() = default;
  // Throws Error(kInvalidInput) if a value is not positive and finite. Rows are kept as given
  // (a PDF that does not sum to 1 is still compared by the formula).
  PdfTable(std::vector<float> pdfs, int bins);

  std::size_t count() const { return count_; }
  int bins() const { return bins_; }
  const float* Row(std::size_t i) const { return pdfs_.data() + i * bins_; }
  const float* LogRow(std::size_t i) const { return logs_.data() + i * bins_; }

 private:
  int bins_ = 0;
  std::size_t count_ = 0;
  std::vector<float> pdfs_;
  std::vector<float> logs_;
};

class Retriever {
 public:
  virtual ~Retriever() = default;
  // The min(n, count) pieces closest to `pdf` (bins values, positive), sorted by
  // (distance, index). Thread-safe: concurrent queries are allowed.
  virtual std::vector<Neighbor> Query(const float* pdf, int n) const = 0;
  virtual const char* Name() const = 0;
  const PdfTable& table() const { return *table_; }

 protected:
  explicit Retriever(std::shared_ptr<const PdfTable> table) : table_(std::move(table)) {}
  std::shared_ptr<const PdfTable> table_;
};

class ExactRetriever final : public Retriever {
 public:
  explicit ExactRetriever(std::shared_ptr<const PdfTable> table);
  std::vector<Neighbor> Query(const float* pdf, int n) const override;
  const char* Name() const override { return "exact"; }
};

class FlannRetriever final : public Retriever {
 public:
  FlannRetriever(std::shared_ptr<const PdfTable> table, const RetrieverSettings& settings);
  ~FlannRetriever() override;
  std::vector<Neighbor> Query(const float* pdf, int n) const override;
  const char* Name() const override { return "flann"; }
  // Changes the search effort of later queries (not thread-safe against running queries).
  void SetSearch(int checks, int rerank);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The retriever `settings` asks for (kAuto: exact below flann_min_pieces, FLANN from there on).
std::unique_ptr<Retriever> MakeRetriever(std::shared_ptr<const PdfTable> table,
                                         const RetrieverSettings& settings);

// Share of `truth`'s indices that `found` also holds (recall@|truth|); 1 for an empty truth.
double Recall(const std::vector<Neighbor>& found, const std::vector<Neighbor>& truth);

}  // namespace choreo::search
