choreo_library(choreo_core)
target_link_libraries(choreo_core ${CHOREO_LIBRARY_SCOPE} Eigen3::Eigen TBB::tbb PkgConfig::FFTW3F
                                         PkgConfig::SOXR)  # soxr: the CQT's octave halving
# sqrt/log without errno, so the audio kernels' loops vectorize (results are unchanged).
target_compile_options(choreo_core PRIVATE -fno-math-errno)
# The pose-distance kernel is compiled once per instruction set and chosen at run time
# (core/motion/pose_distance.cpp), so the binary stays portable. -ffp-contract=off: GCC would fuse
# a * b + c into an FMA in scalar code but not always in vector code, so an element's value would
# depend on whether alignment peeling put it in a scalar or a vector lane, i.e. on the address of
# the caller's buffer. (GCC 12 warns falsely about its own _mm512_undefined_ps in the AVX-512
# intrinsics Eigen uses.)
set_source_files_properties(motion/pose_distance_kernel_avx2.cpp PROPERTIES
                            COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=off")
set_source_files_properties(motion/pose_distance_kernel_avx512.cpp PROPERTIES
                            COMPILE_OPTIONS
                            "-mavx512f;-mavx512dq;-mavx512vl;-mavx2;-mfma;-ffp-contract=off;-Wno-maybe-uninitialized")
