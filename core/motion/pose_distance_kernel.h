// Internal to PoseDistanceJob (pose_distance.cpp): the float products and epilogue for a block of
// rows, compiled once per instruction set (pose_distance_kernel_*.cpp include
// pose_distance_kernel.inc) and picked at run time by what the CPU supports.
#pragma once

#include <cstddef>

namespace choreo::motion::kernel {

// The prepared sides, row-major float matrices (see Prepare in pose_distance.cpp).
struct Sides {
  const float* a_xz;    // a_count x 48: x'_0..23, z'_0..23
  const float* a_y;     // a_count x 24
  const float* a_norm;  // a_count
  std::ptrdiff_t a_count;
  const float* b_xz;    // b_count x 48
  const float* b_zx;    // b_count x 48: z'_0..23, -x'_0..23
  const float* b_y;     // b_count x 24
  const float* b_norm;  // b_count
  std::ptrdiff_t b_count;
};

inline constexpr int kRowBlock = 64;      // rows of `a` per call
inline constexpr int kColumnBlock = 512;  // columns of `b` per product
inline constexpr std::size_t kScratchFloats = 3 * std::size_t(kRowBlock) * kColumnBlock;

// out[i * b_count + j] = D(a_{row0 + i}, b_j) for i < rows (<= kRowBlock), from the closed form
// (no exact refinement). `scratch` holds kScratchFloats floats.
using RowsFunction = void (*)(const Sides& sides, std::ptrdiff_t row0, std::ptrdiff_t rows,
                              float* scratch, float* out);

void RowsGeneric(const Sides&, std::ptrdiff_t, std::ptrdiff_t, float*, float*);
void RowsAvx2(const Sides&, std::ptrdiff_t, std::ptrdiff_t, float*, float*);
void RowsAvx512(const Sides&, std::ptrdiff_t, std::ptrdiff_t, float*, float*);

}  // namespace choreo::motion::kernel
