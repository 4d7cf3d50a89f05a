// The pose-distance kernel with AVX-512 (core/CMakeLists.txt compiles this file with
// -mavx512f -mavx512dq -mavx512vl -mavx2 -mfma); called only on CPUs that have them.
#include "core/motion/pose_distance_kernel.h"

#define Eigen choreo_eigen_avx512
#define CHOREO_KERNEL_ROWS RowsAvx512
#include "core/motion/pose_distance_kernel.inc"
