// Kullback-Leibler divergences between label PDFs (Eq. 1 of the paper uses the symmetric one).
#pragma once

namespace choreo::stats {

// KL(p || q) = sum_i p_i ln(p_i / q_i), in double. A bin with p_i = 0 adds nothing; a bin with
// p_i > 0 and q_i = 0 makes it +infinity.
double KlDivergence(const float* p, const float* q, int bins);

}  // namespace choreo::stats
