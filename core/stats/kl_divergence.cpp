#include "core/stats/kl_divergence.h"

#include <cmath>
#include <limits>

#include "core/stats/codebook.h"

namespace choreo::stats {

double KlDivergence(const float* p, const float* q, int bins) {
  double sum = 0.0;
  for (int i = 0; i < bins; ++i) {
    if (p[i] <= 0.0f) continue;
    if (q[i] <= 0.0f) return std::numeric_limits<double>::infinity();
    sum += double(p[i]) * std::log(double(p[i]) / double(q[i]));
  }
  return sum;
}

// KL(p||q) + KL(q||p) = sum_i (p_i - q_i) ln(p_i / q_i): one logarithm per bin.
double SymmetricKl(const float* p, const float* q, int bins) {
  double sum = 0.0;
  for (int i = 0; i < bins; ++i) {
    const double a = p[i], b = q[i];
    if (a == b) continue;
    if (a <= 0.0 || b <= 0.0) return std::numeric_limits<double>::infinity();
    sum += (a - b) * std::log(a / b);
  }
  return sum;
}

}  // namespace choreo::stats
