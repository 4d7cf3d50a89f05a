#include "core/audio/cqt_filters.h"

#include <gtest/gtest.h>

#include <cmath>

namespace choreo::audio {
namespace {

TEST(AudioCqtFilters, LibrosasFrequenciesQAndLengths) {
  // REFERENCE.md 2.10: Q = 51.9434393, lengths 48793.5 .. 388.61 untuned at 30720 Hz.
  const std::vector<CqtFilter> f = CqtFilterSet(30720, kC1Hz, CqtSettings{});
  ASSERT_EQ(f.size(), 252u);
  EXPECT_NEAR(f[0].frequency, kC1Hz, 1e-12);
  EXPECT_NEAR(f[36].frequency, 2 * kC1Hz, 1e-11);
  for (const CqtFilter& filter : f) EXPECT_NEAR(filter.q, 51.9434393, 1e-6);
  EXPECT_NEAR(f[0].length, 48793.5, 0.05);
  EXPECT_NEAR(f[251].length, 388.61, 0.005);
  // Octaves from the top: rows 216..251 are octave 0, rows 0..35 octave 6.
  EXPECT_EQ(f[251].octave, 0);
  EXPECT_EQ(f[216].octave, 0);
  EXPECT_EQ(f[215].octave, 1);
  EXPECT_EQ(f[0].octave, 6);
  EXPECT_EQ(CqtOctaveCount(CqtSettings{}), 7);
  // Tuning moves every filter by the same factor.
  const double shift = std::pow(2.0, 0.3 / 36);
  const std::vector<CqtFilter> tuned = CqtFilterSet(30720, kC1Hz * shift, CqtSettings{});
  EXPECT_NEAR(tuned[100].frequency / f[100].frequency, shift, 1e-12);
}

TEST(AudioCqtFilters, RejectsBadSettingsAndFiltersAboveNyquist) {
  EXPECT_THROW(CqtFilterSet(7680, kC1Hz, CqtSettings{}), std::exception);
  CqtSettings one_bin;
  one_bin.n_bins = 1;
  EXPECT_THROW(CqtFilterSet(30720, kC1Hz, one_bin), std::exception);
  CqtSettings wide;
  wide.band_halfwidth = 65;
  EXPECT_THROW(CqtFilterSet(30720, kC1Hz, wide), std::exception);
  EXPECT_THROW(CqtFilterSet(0, kC1Hz, CqtSettings{}), std::exception);
}

}  // namespace
}  // namespace choreo::audio
