// Candidate pool: every segment of the retrieved pieces' dances, copied into the DP's arrays, with
// the segments that no beat interval could use (one to one, or with beat multiples as half or
// double time) left out, and everything kept when nothing would be.
#include "search/candidate_pool.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <vector>

#include "core/error.h"
#include "core/motion/pose_distance.h"
#include "tests/search/test_database.h"

namespace choreo::search {
namespace {

const storage::DatabaseIndex& Index() {
  return *testdata::SharedDatabase().index;
}

int LengthOf(int segment) {
  const storage::SegmentRecord& s = Index().segments[segment];
  return s.last_frame - s.first_frame;
}

// Every segment of every track of `pieces`, ascending.
std::vector<int> SegmentsOf(const std::vector<int>& pieces) {
  std::vector<int> all;
  for (int piece : pieces) {
    for (int t : Index().music[piece].tracks) {
      const storage::TrackRecord& track = Index().tracks[t];
      for (int s = track.first_segment; s < track.first_segment + track.segment_count; ++s) {
        all.push_back(s);
      }
    }
  }
  std::sort(all.begin(), all.end());
  return all;
}

// Every piece of the database: their tempi differ, so their segments' lengths do.
std::vector<int> AllPieces() {
  std::vector<int> pieces(Index().music.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) pieces[i] = static_cast<int>(i);
  return pieces;
}

// The segments of every piece whose length L satisfies min * L <= target <= max * L for some
// target: the pool's rule, written from its definition.
std::vector<int> Fitting(const std::vector<int>& targets, double min, double max) {
  std::vector<int> fitting;
  for (int s : SegmentsOf(AllPieces())) {
    for (int target : targets) {
      if (min * LengthOf(s) <= target && target <= max * LengthOf(s)) {
        fitting.push_back(s);
        break;
      }
    }
  }
  return fitting;
}

// The median segment length: some segments fit it within +-5%, others do not.
int SelectiveLength() {
  std::vector<int> lengths;
  for (int s : SegmentsOf(AllPieces())) lengths.push_back(LengthOf(s));
  std::sort(lengths.begin(), lengths.end());
  return lengths[lengths.size() / 2];
}

TEST(CandidatePool, HoldsEverySegmentOfThePiecesOnceWithItsDatabaseValues) {
  const storage::DatabaseIndex& index = Index();
  const CandidatePool pool = MakeCandidatePool(index, {0, 1, 0}, {});
  ASSERT_EQ(pool.segments, SegmentsOf({0, 1}));
  const int K = index.clusters();
  ASSERT_EQ(pool.clusters, K);
  for (int c = 0; c < pool.size(); ++c) {
    const int s = pool.segments[c];
    EXPECT_EQ(pool.lengths[c], LengthOf(s));
    for (int k = 0; k < K; ++k) EXPECT_EQ(pool.histograms[c * K + k], index.SegmentHistogram(s)[k]);
    EXPECT_EQ(pool.first_joints[c * motion::kPoseFloats], index.SegmentFirstJoints(s)[0]);
    EXPECT_EQ(pool.last_joints[c * motion::kPoseFloats + 71], index.SegmentLastJoints(s)[71]);
    const bool continues = c > 0 && pool.segments[c - 1] == s - 1 &&
                           index.segments[s - 1].track == index.segments[s].track;
    EXPECT_EQ(pool.predecessor[c], continues ? c - 1 : -1) << "candidate " << c;
  }
}

TEST(CandidatePool, LeavesOutSegmentsNoBeatIntervalCanUse) {
  const int beat = SelectiveLength();
  PoolSettings settings;
  settings.min_stretch = 0.95, settings.max_stretch = 1.05;
  const std::vector<int> expected = Fitting({beat}, 0.95, 1.05);
  ASSERT_FALSE(expected.empty());
  ASSERT_LT(expected.size(), SegmentsOf(AllPieces()).size()) << "the test needs misfits";
  EXPECT_EQ(MakeCandidatePool(Index(), AllPieces(), {beat}, settings).segments, expected);
}

TEST(CandidatePool, WithBeatMultiplesKeepsHalfAndDoubleTimeFits) {
  const int beat = SelectiveLength();
  PoolSettings one_to_one;
  one_to_one.min_stretch = 0.95, one_to_one.max_stretch = 1.05;
  PoolSettings multiples = one_to_one;
  multiples.beat_multiples = true;
  const std::vector<int> all = SegmentsOf(AllPieces());

  // A song at half the corpus's tempo: each beat lasts two source beats (double time). One to
  // one, (almost) nothing fits; what does not fit is left out.
  const int slow = 2 * beat;
  const std::vector<int> once = Fitting({slow}, 0.95, 1.05);
  // Where nothing fits, everything stays, for the DP's fallback.
  EXPECT_EQ(MakeCandidatePool(Index(), AllPieces(), {slow}, one_to_one).segments,
            once.empty() ? all : once);
  const std::vector<int> doubled = Fitting({slow}, 2 * 0.95, 2 * 1.05);
  std::vector<int> either;
  std::set_union(doubled.begin(), doubled.end(), once.begin(), once.end(),
                 std::back_inserter(either));
  ASSERT_FALSE(doubled.empty());
  ASSERT_LT(either.size(), all.size());
  EXPECT_EQ(MakeCandidatePool(Index(), AllPieces(), {slow}, multiples).segments, either);

  // A song at twice the tempo: two consecutive beats fill one source beat (half time).
  const std::vector<int> fast = {beat / 2, beat - beat / 2};
  std::vector<int> single = Fitting(fast, 0.95, 1.05);
  ASSERT_TRUE(single.empty()) << "no source beat is as short as half the median";
  EXPECT_EQ(MakeCandidatePool(Index(), AllPieces(), fast, one_to_one).segments, all);
  EXPECT_EQ(MakeCandidatePool(Index(), AllPieces(), fast, multiples).segments,
            Fitting({beat}, 0.95, 1.05));
}

TEST(CandidatePool, RejectsBadLimitsAndUnknownPieces) {
  PoolSettings bad;
  bad.min_stretch = 1.5, bad.max_stretch = 1.2;
  EXPECT_THROW(MakeCandidatePool(Index(), {0}, {30}, bad), Error);
  EXPECT_THROW(MakeCandidatePool(Index(), {static_cast<int>(Index().music.size())}, {30}), Error);
}

}  // namespace
}  // namespace choreo::search
