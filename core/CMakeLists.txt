choreo_library(choreo_core)
target_link_libraries(choreo_core ${CHOREO_LIBRARY_SCOPE} Eigen3::Eigen TBB::tbb PkgConfig::FFTW3F
                                         PkgConfig::SOXR)  # soxr: the CQT's octave halving
# sqrt/log without errno, so the audio kernels' loops vectorize (results are unchanged).
target_compile_options(choreo_core PRIVATE -fno-math-errno)
