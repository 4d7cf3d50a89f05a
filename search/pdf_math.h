// Small numeric helpers shared by the retriever and the DP solver: a logarithm that vectorises
// under `#pragma omp simd` without -ffast-math, and the symmetric KL divergence (Eq. 1) of two
// PDFs whose logarithms are already known.
#pragma once

#include <cstdint>
#include <cstring>

namespace choreo::search {

// Natural logarithm of a positive, finite, normal float (Cephes logf's polynomial: error below
// 1e-7). Branch-free, so loops calling it vectorise; every lane computes exactly what a scalar
// call would, which keeps results independent of how a loop is split.
inline float LogPositive(float x) {
  // x = m * 2^exponent with m in [sqrt(1/2), sqrt(2)), found by integer arithmetic alone.
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  bits += 0x3f800000u - 0x3f3504f3u;
  const int exponent = static_cast<int>(bits >> 23) - 0x7f;
  bits = (bits & 0x007fffffu) + 0x3f3504f3u;
  float m;
  std::memcpy(&m, &bits, sizeof m);
  const float f = m - 1.0f;
  const float z = f * f;
  float y = 7.0376836292e-2f;
  y = y * f - 1.1514610310e-1f;
  y = y * f + 1.1676998740e-1f;
  y = y * f - 1.2420140846e-1f;
  y = y * f + 1.4249322787e-1f;
  y = y * f - 1.6668057665e-1f;
  y = y * f + 2.0000714765e-1f;
  y = y * f - 2.4999993993e-1f;
  y = y * f + 3.3333331174e-1f;
  y = y * f * z;
  const float e = static_cast<float>(exponent);
  y += -2.12194440e-4f * e;
  y += -0.5f * z;
  return f + y + 0.693359375f * e;
}

// KL(p||q) + KL(q||p) = sum_b (p_b - q_b)(log p_b - log q_b), given the logarithms.
inline float SymmetricKlWithLogs(const float* p, const float* log_p, const float* q,
                                 const float* log_q, int bins) {
  float sum = 0.0f;
#pragma omp simd reduction(+ : sum)
  for (int b = 0; b < bins; ++b) sum += (p[b] - q[b]) * (log_p[b] - log_q[b]);
  return sum;
}

}  // namespace choreo::search
