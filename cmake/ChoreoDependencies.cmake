# Every third-party package, found through its own CMake config or its pkg-config file.
# scripts/setup-debian.sh installs them on Debian 12.
find_package(PkgConfig REQUIRED)

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(TBB REQUIRED CONFIG)
find_package(Eigen3 3.3 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3.9 REQUIRED CONFIG)

pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(MPG123 REQUIRED IMPORTED_TARGET libmpg123)  # MP3 decoded quietly (storage/audio_file)
pkg_check_modules(SOXR REQUIRED IMPORTED_TARGET soxr)
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# Cairo draws text through fontconfig; the contact sheet frees its caches at exit (LeakSanitizer).
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
pkg_check_modules(ZLIB REQUIRED IMPORTED_TARGET zlib)  # the static HDF5 archive's deflate filter
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)  # the NPZ container (storage/npz)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)  # the database's checksums (XXH64)
# The serial HDF5 build: Debian's plain "hdf5" pkg-config name may point at the MPI build.
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-serial)
# Debian's shared HDF5 links libcurl for its S3 driver, which choreo never uses; loading libcurl and
# its TLS, Kerberos and LDAP libraries cost every choreo process about 18 ms of its ~50 ms start-up
# (docs/search.md, "Throughput"). Executables link HDF5's static archive, which brings only the
# objects choreo calls; shared objects (the Python module) keep the shared library.
find_library(CHOREO_HDF5_ARCHIVE NAMES libhdf5.a PATHS ${HDF5_LIBRARY_DIRS} NO_DEFAULT_PATH)
find_library(CHOREO_SZIP_LIBRARY NAMES sz)  # the archive's SZIP filter
add_library(choreo_hdf5 INTERFACE)
if(CHOREO_HDF5_ARCHIVE AND CHOREO_SZIP_LIBRARY)
  target_include_directories(choreo_hdf5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
  set(is_executable "$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>")
  target_link_libraries(choreo_hdf5 INTERFACE
                        "$<${is_executable}:${CHOREO_HDF5_ARCHIVE}>"
                        "$<${is_executable}:${CHOREO_SZIP_LIBRARY}>"
                        "$<${is_executable}:PkgConfig::ZLIB>" "$<${is_executable}:${CMAKE_DL_LIBS}>"
                        "$<$<NOT:${is_executable}>:PkgConfig::HDF5>")
else()
  target_link_libraries(choreo_hdf5 INTERFACE PkgConfig::HDF5)
endif()

# FLANN's own flann.pc "Requires: hdf5", which resolves to Debian's MPI HDF5. choreo uses FLANN's
# header-only C++ API (no FLANN HDF5 I/O), so take only its paths and link lz4, which FLANN 1.9.2's
# serialisation code calls.
pkg_check_modules(FLANN_PC QUIET flann)
pkg_get_variable(FLANN_INCLUDEDIR flann includedir)
if(NOT FLANN_PC_FOUND OR NOT FLANN_INCLUDEDIR)
  message(FATAL_ERROR "FLANN not found (pkg-config flann); run scripts/setup-debian.sh")
endif()
set(FLANN_VERSION ${FLANN_PC_VERSION})
add_library(choreo_flann INTERFACE)
target_include_directories(choreo_flann SYSTEM INTERFACE ${FLANN_INCLUDEDIR})
target_link_libraries(choreo_flann INTERFACE PkgConfig::LZ4)

if(CHOREO_BUILD_TESTS)
  find_package(GTest REQUIRED CONFIG)
endif()
if(CHOREO_BUILD_BENCH)
  find_package(benchmark REQUIRED CONFIG)
endif()
