// core/communicator.h: the single-process job, contiguous rank ranges, the cost-balanced
// assignment and the byte packing the collectives carry.
#include "core/communicator.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace choreo {
namespace {

TEST(Communicator, WithoutALauncherTheJobIsOneProcessAndCollectivesAreTheIdentity) {
  Communicator& world = World();
  EXPECT_EQ(world.rank(), 0);
  EXPECT_EQ(world.size(), 1);
  world.Barrier();
  EXPECT_EQ(world.AllGather("abc"), std::vector<std::string>{"abc"});
  EXPECT_EQ(world.Gather("xyz", 0), std::vector<std::string>{"xyz"});
  std::string bytes = "kept";
  world.Broadcast(&bytes, 0);
  EXPECT_EQ(bytes, "kept");
}

TEST(Communicator, RankRangesCoverEveryItemOnceInOrderAndDifferByOneAtMost) {
  for (std::size_t count : {0u, 1u, 5u, 7u, 100u}) {
    for (int ranks : {1, 2, 3, 8}) {
      std::size_t next = 0, smallest = count, largest = 0;
      for (int r = 0; r < ranks; ++r) {
        const RankRange range = RangeOfRank(count, r, ranks);
        EXPECT_EQ(range.begin, next);
        next = range.end;
        smallest = std::min(smallest, range.end - range.begin);
        largest = std::max(largest, range.end - range.begin);
      }
      EXPECT_EQ(next, count);
      EXPECT_LE(largest - smallest, 1u);
    }
  }
}

TEST(Communicator, AssignByCostGivesTheLongestJobsFirstToTheLeastLoadedRank) {
  // By hand: 9 -> 0, 7 -> 1, 5 -> 1 (7 < 9), 3 -> 0 (9 < 12), 3 -> 0 (tie: lower rank), 1 -> 1.
  const std::vector<std::uint64_t> costs = {5, 9, 1, 7, 3, 3};
  const std::vector<int> owner = AssignByCost(costs, 2);
  EXPECT_EQ(owner, (std::vector<int>{1, 0, 1, 1, 0, 0}));
  std::uint64_t load[2] = {0, 0};
  for (std::size_t i = 0; i < costs.size(); ++i) load[owner[i]] += costs[i];
  EXPECT_EQ(load[0], 15u);
  EXPECT_EQ(load[1], 13u);
  EXPECT_EQ(AssignByCost(costs, 1), std::vector<int>(costs.size(), 0));
  EXPECT_EQ(AssignByCost(costs, 2), owner);  // deterministic
}

TEST(Communicator, BytesReadBackAsWrittenAndATruncatedMessageIsAnError) {
  ByteWriter out;
  out.Put(42);
  out.PutString("rank one");
  out.PutVector(std::vector<float>{1.5f, -2.0f});
  out.Put(3.25);
  ByteReader in(out.bytes());
  EXPECT_EQ(in.Get<int>(), 42);
  EXPECT_EQ(in.GetString(), "rank one");
  EXPECT_EQ(in.GetVector<float>(), (std::vector<float>{1.5f, -2.0f}));
  EXPECT_EQ(in.Get<double>(), 3.25);
  EXPECT_TRUE(in.done());
  const std::string cut = out.bytes().substr(0, 10);
  ByteReader short_in(cut);
  short_in.Get<int>();
  EXPECT_THROW(short_in.GetString(), Error);
}

}  // namespace
}  // namespace choreo
