// What `choreo index` shares between the ranks of an MPI job (docs/scale.md): the pass-1 jobs are
// dealt out by file size, each rank's scans go to every rank, the pass-2 shards are dealt out in
// turn and their manifest entries gathered on rank 0. With one process every function is the
// identity, so the build is the same code at any number of ranks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "indexer/corpus.h"
#include "indexer/source_scan.h"
#include "storage/dance_database.h"

namespace choreo::indexer {

// Pass 1 jobs: Corpus::music in order, then Corpus::tracks. The rank running each job, balanced by
// file size (AssignByCost). Depends only on the corpus and the number of ranks.
std::vector<int> AssignPassOneJobs(const Corpus& corpus, int ranks);

// After every rank ran its jobs of `owner` into `music` and `motion` (the rest left empty), gives
// every rank every scan.
void ShareScans(const std::vector<int>& owner, std::vector<MusicScan>* music,
                std::vector<MotionScan>* motion);

// The rank that writes shard `index`: shards go out in turn.
int ShardOwner(int index);

// Gathers on rank 0 the manifest entries each rank filled in `records` (by shard index) and the
// number of shards it kept from an earlier build; on other ranks leaves them as they are.
void GatherShardRecords(std::vector<storage::ShardRecord>* records, int* shards_reused);

}  // namespace choreo::indexer
