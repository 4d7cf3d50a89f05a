// The pose-alignment kernel of the search (docs/architecture.md, Generation step 2): D_pose from
// every candidate's last pose to every candidate's first pose, on root-relative joints, through the
// motion engineer's batched PoseDistanceJob (threaded, byte-identical at any thread count).
// A candidate that continues another in its source dance follows it at cost 0.
#pragma once

#include <vector>

#include "search/candidate_pool.h"

namespace choreo::search {

// C x C, row-major by successor: [j * C + k] = D(last pose of k -> first pose of j), the layout
// DpProblem::transitions reads.
std::vector<float> TransitionCosts(const CandidatePool& pool);

// D_pose from one pose (kJointCount x 3 FK joints, metres) to every candidate's first pose.
std::vector<float> InitialCosts(const CandidatePool& pool, const float* joints);

// Joints relative to the root joint (joint 0), as the kernel measures them: `count` poses.
std::vector<float> RootRelative(const float* joints, std::size_t count);

}  // namespace choreo::search
