// Retriever: the exact scan is the reference (checked against a direct double-precision
// formula), the FLANN index is measured against it by recall, and both rank by the same code.
#include "search/retriever.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/error.h"
#include "search/synthetic_pdfs.h"

namespace choreo::search {
namespace {

double SymKlReference(const float* p, const float* q, int bins) {
  double sum = 0.0;
  for (int b = 0; b < bins; ++b) {
    sum += (double(p[b]) - q[b]) * (std::log(double(p[b])) - std::log(double(q[b])));
  }
  return sum;
}

std::shared_ptr<const PdfTable> Table(const SyntheticPdfs& pdfs) {
  return std::make_shared<const PdfTable>(pdfs.pdfs, pdfs.bins);
}

TEST(Retriever, ExactScanReturnsTheTrueNearestInOrder) {
  SyntheticPdfSettings settings;
  settings.bins = 16;
  const SyntheticPdfs db = MakeSyntheticPdfs(500, settings);
  const SyntheticPdfs queries = MakeSyntheticPdfs(20, settings, /*draw=*/7);
  ExactRetriever exact(Table(db));
  for (std::size_t q = 0; q < queries.styles.size(); ++q) {
    const float* query = queries.pdfs.data() + q * db.bins;
    const auto found = exact.Query(query, 10);
    ASSERT_EQ(found.size(), 10u);
    std::vector<std::pair<double, int>> all;
    for (int i = 0; i < 500; ++i) {
      all.push_back({SymKlReference(db.pdfs.data() + i * db.bins, query, db.bins), i});
    }
    std::sort(all.begin(), all.end());
    for (int k = 0; k < 10; ++k) {
      EXPECT_NEAR(found[k].distance, all[k].first, 1e-5 * (1 + all[k].first));
      if (k > 0) {
        EXPECT_LE(found[k - 1].distance, found[k].distance);
      }
    }
    // The set agrees with the reference up to float rounding at the boundary.
    int same = 0;
    for (int k = 0; k < 10; ++k) {
      for (const Neighbor& n : found) same += n.index == all[k].second;
    }
    EXPECT_GE(same, 9);
  }
}

TEST(Retriever, DistanceIsSymmetricAndZeroForItself) {
  const SyntheticPdfs db = MakeSyntheticPdfs(50, {});
  ExactRetriever exact(Table(db));
  const auto self = exact.Query(db.pdfs.data() + 3 * db.bins, 1);
  ASSERT_EQ(self.size(), 1u);
  EXPECT_EQ(self[0].index, 3);
  EXPECT_NEAR(self[0].distance, 0.0, 1e-6);
  const float* a = db.pdfs.data();
  const float* b = db.pdfs.data() + db.bins;
  EXPECT_NEAR(SymKlReference(a, b, db.bins), SymKlReference(b, a, db.bins), 1e-12);
}

TEST(Retriever, NLargerThanTheTableReturnsEverythingAndNonPositiveNReturnsNothing) {
  const SyntheticPdfs db = MakeSyntheticPdfs(5, {});
  ExactRetriever exact(Table(db));
  EXPECT_EQ(exact.Query(db.pdfs.data(), 50).size(), 5u);
  EXPECT_TRUE(exact.Query(db.pdfs.data(), 0).empty());
}

TEST(Retriever, FlannRecallAgainstTheExactScan) {
  SyntheticPdfSettings settings;
  settings.styles = 20;
  const SyntheticPdfs db = MakeSyntheticPdfs(20000, settings);
  const SyntheticPdfs queries = MakeSyntheticPdfs(50, settings, /*draw=*/3);
  auto table = Table(db);
  ExactRetriever exact(table);
  RetrieverSettings flann_settings;
  flann_settings.kind = RetrieverSettings::Kind::kFlann;
  FlannRetriever flann(table, flann_settings);
  double recall = 0.0;
  for (std::size_t q = 0; q < queries.styles.size(); ++q) {
    const float* query = queries.pdfs.data() + q * db.bins;
    const auto truth = exact.Query(query, 10);
    const auto found = flann.Query(query, 10);
    ASSERT_EQ(found.size(), 10u);
    // Re-ranked exactly: whatever FLANN finds carries the exact distance, in order.
    for (std::size_t k = 1; k < found.size(); ++k) {
      EXPECT_LE(found[k - 1].distance, found[k].distance);
    }
    EXPECT_GE(found[0].distance, truth[0].distance);
    recall += Recall(found, truth);
  }
  recall /= double(queries.styles.size());
  EXPECT_GE(recall, 0.95) << "recall@10 of the FLANN index";
}

TEST(Retriever, FlannBuildIsReproducible) {
  const SyntheticPdfs db = MakeSyntheticPdfs(3000, {});
  const SyntheticPdfs queries = MakeSyntheticPdfs(10, {}, 5);
  auto table = Table(db);
  RetrieverSettings settings;
  settings.checks = 64;  // few checks: approximate, so two different trees would show
  FlannRetriever a(table, settings), b(table, settings);
  for (std::size_t q = 0; q < 10; ++q) {
    const auto x = a.Query(queries.pdfs.data() + q * db.bins, 10);
    const auto y = b.Query(queries.pdfs.data() + q * db.bins, 10);
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t k = 0; k < x.size(); ++k) {
      EXPECT_EQ(x[k].index, y[k].index);
      EXPECT_EQ(x[k].distance, y[k].distance);
    }
  }
}

TEST(Retriever, AutoPicksExactForSmallTablesAndFlannForLarge) {
  const SyntheticPdfs db = MakeSyntheticPdfs(100, {});
  RetrieverSettings settings;
  settings.flann_min_pieces = 1000;
  EXPECT_STREQ(MakeRetriever(Table(db), settings)->Name(), "exact");
  settings.flann_min_pieces = 100;
  EXPECT_STREQ(MakeRetriever(Table(db), settings)->Name(), "flann");
}

TEST(Retriever, RetrievesTheStyleOfHeldOutPieces) {
  SyntheticPdfSettings settings;
  settings.styles = 10;
  const SyntheticPdfs db = MakeSyntheticPdfs(60, settings);
  const SyntheticPdfs queries = MakeSyntheticPdfs(100, settings, 11);
  ExactRetriever exact(Table(db));
  int right = 0;
  for (std::size_t q = 0; q < 100; ++q) {
    const auto best = exact.Query(queries.pdfs.data() + q * db.bins, 1);
    right += db.styles[best[0].index] == queries.styles[q];
  }
  EXPECT_GE(right, 90);
}

TEST(Retriever, BadPdfsAreRejected) {
  std::vector<float> pdfs = {0.5f, 0.5f, 1.0f, 0.0f};  // a zero bin: KL is infinite
  EXPECT_THROW(PdfTable(pdfs, 2), Error);
  EXPECT_THROW(PdfTable({0.5f, 0.5f, 1.0f}, 2), Error);
  const SyntheticPdfs db = MakeSyntheticPdfs(5, {});
  ExactRetriever exact(Table(db));
  std::vector<float> query(db.bins, 0.0f);
  EXPECT_THROW(exact.Query(query.data(), 1), Error);
  RetrieverSettings settings;
  settings.checks = 0;
  EXPECT_THROW(settings.Validate(), Error);
}

}  // namespace
}  // namespace choreo::search
