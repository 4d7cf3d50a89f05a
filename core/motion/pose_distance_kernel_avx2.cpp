// The pose-distance kernel with AVX2 and FMA (core/CMakeLists.txt compiles this file with
// -mavx2 -mfma); called only on CPUs that have them.
#include "core/motion/pose_distance_kernel.h"

#define Eigen choreo_eigen_avx2
#define CHOREO_KERNEL_ROWS RowsAvx2
#include "core/motion/pose_distance_kernel.inc"
