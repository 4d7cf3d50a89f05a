// `mpirun -n R choreo batch` (docs/scale.md): the songs are dealt out across ranks by their samples
// (frames x channels, AssignByCost), each rank runs its share with RunBatch, and rank 0 gathers
// every song's outcome, in job order, for the one batch-summary.json. With one process both are the
// identity.
#pragma once

#include <vector>

#include "search/batch.h"

namespace choreo::search {

// This rank's jobs, in job order.
std::vector<BatchJob> JobsOfThisRank(const std::vector<BatchJob>& jobs);

// On rank 0: `*summary` becomes the whole job's, songs in the order of `jobs` (the wall time is
// the slowest rank's); elsewhere left as it is.
void GatherBatchSummary(const std::vector<BatchJob>& jobs, BatchSummary* summary);

}  // namespace choreo::search
