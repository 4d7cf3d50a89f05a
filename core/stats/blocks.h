// Fixed partitioning for deterministic parallel reductions: work is cut into blocks whose bounds
// depend only on the element count, every block writes its own partial result, and the caller
// reduces the partials in block order. The result is therefore the same at any thread count, and,
// with BlockPartials, for any number of MPI ranks (each computes a contiguous range of blocks).
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

#include "core/communicator.h"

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

// The blocks of [0, count) this rank computes in BlockPartials: a contiguous range.
inline RankRange BlocksOfThisRank(std::size_t count, std::size_t block_rows = kBlockRows) {
  return RangeOfRank(BlockCount(count, block_rows), World().rank(), World().size());
}

// Every block's partial result of `width` doubles, block-major, on every rank: this rank's blocks
// are computed in parallel by fn(block, begin, end, double* partial) (the partial starts at 0),
// the others come from the other ranks. Reduce them in block order.
template <typename Fn>
std::vector<double> BlockPartials(std::size_t count, std::size_t width, Fn&& fn) {
  const std::size_t blocks = BlockCount(count);
  std::vector<double> partial(blocks * width, 0.0);
  const RankRange mine = BlocksOfThisRank(count);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(mine.begin, mine.end, 1),
      [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t b = range.begin(); b != range.end(); ++b) {
          fn(b, b * kBlockRows, std::min(count, (b + 1) * kBlockRows), partial.data() + b * width);
        }
      },
      tbb::simple_partitioner());
  Communicator& world = World();
  if (world.size() == 1) return partial;
  const std::vector<std::string> parts = world.AllGather(
      std::string(reinterpret_cast<const char*>(partial.data() + mine.begin * width),
                  (mine.end - mine.begin) * width * sizeof(double)));
  for (int r = 0; r < world.size(); ++r) {
    const RankRange theirs = RangeOfRank(blocks, r, world.size());
    std::memcpy(partial.data() + theirs.begin * width, parts[std::size_t(r)].data(),
                parts[std::size_t(r)].size());
  }
  return partial;
}

// Makes `values` (one per row of [0, count)) whole on every rank, after each rank has filled the
// rows of its BlockPartials blocks.
template <typename T>
void ShareRowsOfBlocks(std::vector<T>* values) {
  Communicator& world = World();
  if (world.size() == 1) return;
  const std::size_t count = values->size(), blocks = BlockCount(count);
  const auto rows_of = [&](int rank) {
    const RankRange b = RangeOfRank(blocks, rank, world.size());
    return RankRange{b.begin * kBlockRows, std::min(count, b.end * kBlockRows)};
  };
  const RankRange mine = rows_of(world.rank());
  const std::vector<std::string> parts =
      world.AllGather(std::string(reinterpret_cast<const char*>(values->data() + mine.begin),
                                  (mine.end - mine.begin) * sizeof(T)));
  for (int r = 0; r < world.size(); ++r) {
    std::memcpy(values->data() + rows_of(r).begin, parts[std::size_t(r)].data(),
                parts[std::size_t(r)].size());
  }
}

}  // namespace choreo::stats
