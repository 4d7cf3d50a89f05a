#include "core/audio/shared_cache.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace choreo::audio {
namespace {

TEST(AudioSharedCache, BuildsOncePerKeyAndSharesTheValue) {
  SharedCache<int, int> cache(8);
  int builds = 0;
  auto build = [&](int v) {
    return [&builds, v] {
      ++builds;
      return std::make_shared<const int>(v);
    };
  };
  const auto a = cache.Get(1, build(10));
  const auto b = cache.Get(1, build(99));
  EXPECT_EQ(a.get(), b.get());
  EXPECT_EQ(*b, 10);
  EXPECT_EQ(builds, 1);
  EXPECT_EQ(*cache.Get(2, build(20)), 20);
  EXPECT_EQ(builds, 2);
}

TEST(AudioSharedCache, EmptiesAtCapacityButHandedOutValuesLive) {
  SharedCache<int, int> cache(2);
  const auto first = cache.Get(1, [] { return std::make_shared<const int>(1); });
  cache.Get(2, [] { return std::make_shared<const int>(2); });
  cache.Get(3, [] { return std::make_shared<const int>(3); });  // full: emptied, then 3 stored
  int rebuilt = 0;
  cache.Get(1, [&] {
    ++rebuilt;
    return std::make_shared<const int>(1);
  });
  EXPECT_EQ(rebuilt, 1);
  EXPECT_EQ(*first, 1);
}

TEST(AudioSharedCache, ConcurrentCallersGetOneValue) {
  SharedCache<int, int> cache(4);
  std::atomic<int> builds{0};
  std::vector<const int*> seen(8);
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      seen[t] = cache
                    .Get(7,
                         [&] {
                           ++builds;
                           return std::make_shared<const int>(7);
                         })
                    .get();
    });
  }
  for (std::thread& t : threads) t.join();
  // Several threads may build at once; the first one stored is what everyone keeps getting.
  const auto stored = cache.Get(7, [] { return std::make_shared<const int>(0); });
  EXPECT_EQ(*stored, 7);
  EXPECT_GE(builds.load(), 1);
  for (const int* p : seen) EXPECT_EQ(p, stored.get());
}

}  // namespace
}  // namespace choreo::audio
