#include "cli/version.h"

#include <cairo.h>
#include <fftw3.h>
#include <hdf5.h>
#include <omp.h>
#include <sndfile.h>
#include <soxr.h>
#include <zip.h>

#include <flann/config.h>
#include <tbb/version.h>
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <sstream>

#include "choreo/build_info.h"

namespace choreo::cli {

std::string VersionText() {
  unsigned h5_major = 0, h5_minor = 0, h5_release = 0;
  H5get_libversion(&h5_major, &h5_minor, &h5_release);
  std::ostringstream out;
  out << "choreo " << CHOREO_VERSION_STRING << " (commit " << CHOREO_GIT_COMMIT << ")\n"
      << "  Eigen " << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "."
      << EIGEN_MINOR_VERSION << "\n"
      << "  oneTBB " << TBB_runtime_version() << "\n"
      << "  OpenMP " << _OPENMP << " (SIMD directives)\n"
      << "  FLANN " << FLANN_VERSION_ << "\n"
      << "  HDF5 " << h5_major << "." << h5_minor << "." << h5_release << "\n"
      << "  " << sf_version_string() << "\n"
      << "  " << fftwf_version << "\n"
      << "  " << soxr_version() << "\n"
      << "  libzip " << zip_libzip_version() << "\n"
      << "  cairo " << cairo_version_string() << "\n"
      << "  nlohmann-json " << NLOHMANN_JSON_VERSION_MAJOR << "." << NLOHMANN_JSON_VERSION_MINOR
      << "." << NLOHMANN_JSON_VERSION_PATCH << "\n";
  return out.str();
}

}  // namespace choreo::cli
