// The pose-distance kernel for the baseline instruction set of the build.
#include "core/motion/pose_distance_kernel.h"

#define Eigen choreo_eigen_generic
#define CHOREO_KERNEL_ROWS RowsGeneric
#include "core/motion/pose_distance_kernel.inc"
