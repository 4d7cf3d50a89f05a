// Fixed partitioning for deterministic parallel reductions: work is cut into blocks whose bounds
// depend only on the element count, every block writes its own partial result, and the caller
// reduces the partials in block order. The result is therefore the same at any thread count.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cstddef>

namespace choreo::stats {

inline constexpr std::size_t kBlockRows = 4096;

inline std::size_t BlockCount(std::size_t count, std::size_t block_rows = kBlockRows) {
  return (count + block_rows - 1) / block_rows;
}

// Calls fn(block, begin, end) for every block of `block_rows` rows of [0, count), in parallel.
template <typename Fn>
void ForEachBlock(std::size_t count, std::size_t block_rows, Fn&& fn) {
  const std::size_t blocks = BlockCount(count, block_rows);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, blocks, 1),
      [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t b = range.begin(); b != range.end(); ++b) {
          fn(b, b * block_rows, std::min(count, (b + 1) * block_rows));
        }
      },
      tbb::simple_partitioner());
}

}  // namespace choreo::stats
