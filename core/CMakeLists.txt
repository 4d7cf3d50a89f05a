choreo_library(choreo_core)
target_link_libraries(choreo_core ${CHOREO_LIBRARY_SCOPE} Eigen3::Eigen TBB::tbb PkgConfig::FFTW3F
                                         PkgConfig::SOXR)  # soxr: the CQT's octave halving
# sqrt/log without errno, so the audio kernels' loops vectorize (results are unchanged); no
# contraction into FMA even on FMA targets, so every build rounds each product as librosa's
# float32 code does, the AVX2 and baseline clones agree (core/util/simd.h), and an element's
# value does not depend on whether alignment peeling put it in a scalar or a vector lane.
target_compile_options(choreo_core PRIVATE -fno-math-errno -ffp-contract=off)
# The pose-distance kernel is compiled once per instruction set and chosen at run time
# (core/motion/pose_distance.cpp), so the binary stays portable. (GCC 12 warns falsely about its
# own _mm512_undefined_ps (`__m512 __Y = __Y;`) in the AVX-512 intrinsics Eigen uses.)
set_source_files_properties(motion/pose_distance_kernel_avx2.cpp PROPERTIES
                            COMPILE_OPTIONS "-mavx2;-mfma")
set_source_files_properties(motion/pose_distance_kernel_avx512.cpp PROPERTIES
                            COMPILE_OPTIONS
                            "-mavx512f;-mavx512dq;-mavx512vl;-mavx2;-mfma;-Wno-maybe-uninitialized;-Wno-uninitialized")
