#include "search/retriever.h"

#include <flann/flann.hpp>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>

#include "core/error.h"
#include "search/pdf_math.h"

namespace choreo::search {
namespace {

// (distance, index) order: ties go to the lower index, so results never depend on scan order.
bool Closer(const Neighbor& a, const Neighbor& b) {
  return a.distance != b.distance ? a.distance < b.distance : a.index < b.index;
}

// Keeps the n closest neighbours seen so far in a max-heap (the worst on top).
class TopN {
 public:
  explicit TopN(std::size_t n) : n_(n) { heap_.reserve(n); }
  bool WouldAccept(double distance) const {
    return heap_.size() < n_ || distance <= heap_.front().distance;
  }
  void Offer(int index, double distance) {
    const Neighbor candidate{index, distance};
    if (heap_.size() < n_) {
      heap_.push_back(candidate);
      std::push_heap(heap_.begin(), heap_.end(), Closer);
    } else if (Closer(candidate, heap_.front())) {
      std::pop_heap(heap_.begin(), heap_.end(), Closer);
      heap_.back() = candidate;
      std::push_heap(heap_.begin(), heap_.end(), Closer);
    }
  }
  std::vector<Neighbor> Sorted() {
    std::sort(heap_.begin(), heap_.end(), Closer);
    return std::move(heap_);
  }

 private:
  std::size_t n_;
  std::vector<Neighbor> heap_;
};

std::vector<float> LogsOf(const float* pdf, int bins) {
  std::vector<float> logs(bins);
  for (int b = 0; b < bins; ++b) {
    Require(std::isfinite(pdf[b]) && pdf[b] > 0.0f, ErrorKind::kInvalidInput, [&] {
      return "retriever: query PDF bin " + std::to_string(b) + " is not positive and finite";
    });
    logs[b] = LogPositive(pdf[b]);
  }
  return logs;
}

// FLANN draws its k-means++ centres from std::rand(): one build at a time, freshly seeded.
std::mutex& FlannSeedMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

void RetrieverSettings::Validate() const {
  Require(flann_min_pieces >= 1, ErrorKind::kUsage, "retriever: flann_min_pieces must be >= 1");
  Require(branching >= 2 && branching <= 1024, ErrorKind::kUsage,
          "retriever: branching must be in 2..1024");
  Require(iterations >= 1, ErrorKind::kUsage, "retriever: iterations must be >= 1");
  Require(checks >= 1, ErrorKind::kUsage, "retriever: checks must be >= 1");
  Require(rerank >= 1, ErrorKind::kUsage, "retriever: rerank must be >= 1");
}

const char* ToString(RetrieverSettings::Kind kind) {
  switch (kind) {
    case RetrieverSettings::Kind::kAuto: return "auto";
    case RetrieverSettings::Kind::kExact: return "exact";
    case RetrieverSettings::Kind::kFlann: return "flann";
  }
  return "?";
}

PdfTable::PdfTable(std::vector<float> pdfs, int bins) : bins_(bins), pdfs_(std::move(pdfs)) {
  Require(bins >= 1, ErrorKind::kInvalidInput, "retriever: PDFs need at least one bin");
  Require(pdfs_.size() % std::size_t(bins) == 0, ErrorKind::kInvalidInput,
          "retriever: PDF table size " + std::to_string(pdfs_.size()) +
              " is not a multiple of the bin count " + std::to_string(bins));
  count_ = pdfs_.size() / bins;
  logs_.resize(pdfs_.size());
  for (std::size_t i = 0; i < pdfs_.size(); ++i) {
    Require(std::isfinite(pdfs_[i]) && pdfs_[i] > 0.0f, ErrorKind::kInvalidInput, [&] {
      return "retriever: PDF " + std::to_string(i / bins) + " bin " + std::to_string(i % bins) +
             " is not positive and finite (PDFs must be smoothed)";
    });
    logs_[i] = LogPositive(pdfs_[i]);
  }
}

ExactRetriever::ExactRetriever(std::shared_ptr<const PdfTable> table)
    : Retriever(std::move(table)) {}

std::vector<Neighbor> ExactRetriever::Query(const float* pdf, int n) const {
  const PdfTable& table = *table_;
  const int bins = table.bins();
  const std::vector<float> log_q = LogsOf(pdf, bins);
  TopN top(std::min<std::size_t>(std::max(n, 0), table.count()));
  if (n <= 0) return {};
  for (std::size_t i = 0; i < table.count(); ++i) {
    const double d = SymmetricKlWithLogs(table.Row(i), table.LogRow(i), pdf, log_q.data(), bins);
    if (top.WouldAccept(d)) top.Offer(static_cast<int>(i), d);
  }
  return top.Sorted();
}

struct FlannRetriever::Impl {
  using Distance = flann::L2<float>;
  RetrieverSettings settings;
  std::vector<float> embedding;  // sqrt of every PDF: L2 here is the Hellinger distance
  std::unique_ptr<flann::KMeansIndex<Distance>> index;
};

FlannRetriever::FlannRetriever(std::shared_ptr<const PdfTable> table,
                               const RetrieverSettings& settings)
    : Retriever(std::move(table)), impl_(std::make_unique<Impl>()) {
  settings.Validate();
  const PdfTable& t = *table_;
  Require(t.count() > 0, ErrorKind::kInvalidInput, "retriever: no PDFs to index");
  impl_->settings = settings;
  impl_->embedding.resize(t.count() * t.bins());
  for (std::size_t i = 0; i < impl_->embedding.size(); ++i) {
    impl_->embedding[i] = std::sqrt(t.Row(0)[i]);
  }
  // FLANN's hierarchical k-means tree with k-means++ centres (seeded through std::rand). Its
  // randomized kd-tree would do as well, but FLANN 1.9.2 shuffles those trees with
  // std::random_device, so two builds differ; the k-means tree is reproducible.
  const flann::Matrix<float> data(impl_->embedding.data(), t.count(), t.bins());
  flann::KMeansIndexParams params(settings.branching, settings.iterations,
                                  flann::FLANN_CENTERS_KMEANSPP, 0.2f);
  std::lock_guard<std::mutex> lock(FlannSeedMutex());
  flann::seed_random(settings.seed);
  impl_->index = std::make_unique<flann::KMeansIndex<Impl::Distance>>(data, params);
  impl_->index->buildIndex();
}

FlannRetriever::~FlannRetriever() = default;

void FlannRetriever::SetSearch(int checks, int rerank) {
  RetrieverSettings changed = impl_->settings;
  changed.checks = checks;
  changed.rerank = rerank;
  changed.Validate();
  impl_->settings = changed;
}

std::vector<Neighbor> FlannRetriever::Query(const float* pdf, int n) const {
  const PdfTable& table = *table_;
  const int bins = table.bins();
  if (n <= 0) return {};
  const std::vector<float> log_q = LogsOf(pdf, bins);
  std::vector<float> root(bins);
  for (int b = 0; b < bins; ++b) root[b] = std::sqrt(pdf[b]);

  const std::size_t wanted =
      std::min<std::size_t>(std::max(impl_->settings.rerank, n), table.count());
  flann::KNNResultSet2<float> approximate(wanted);
  flann::SearchParams params(impl_->settings.checks);
  impl_->index->findNeighbors(approximate, root.data(), params);
  std::vector<std::size_t> indices(approximate.size());
  std::vector<float> distances(approximate.size());
  approximate.copy(indices.data(), distances.data(), indices.size(), false);

  TopN top(std::min<std::size_t>(n, table.count()));
  for (std::size_t i : indices) {
    const double d = SymmetricKlWithLogs(table.Row(i), table.LogRow(i), pdf, log_q.data(), bins);
    top.Offer(static_cast<int>(i), d);
  }
  return top.Sorted();
}

std::unique_ptr<Retriever> MakeRetriever(std::shared_ptr<const PdfTable> table,
                                         const RetrieverSettings& settings) {
  settings.Validate();
  const bool flann = settings.kind == RetrieverSettings::Kind::kFlann ||
                     (settings.kind == RetrieverSettings::Kind::kAuto &&
                      table->count() >= settings.flann_min_pieces);
  if (flann) return std::make_unique<FlannRetriever>(std::move(table), settings);
  return std::make_unique<ExactRetriever>(std::move(table));
}

double Recall(const std::vector<Neighbor>& found, const std::vector<Neighbor>& truth) {
  if (truth.empty()) return 1.0;
  std::size_t hits = 0;
  for (const Neighbor& t : truth) {
    for (const Neighbor& f : found) {
      if (f.index == t.index) {
        ++hits;
        break;
      }
    }
  }
  return double(hits) / double(truth.size());
}

}  // namespace choreo::search
