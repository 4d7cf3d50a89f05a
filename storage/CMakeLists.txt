choreo_library(choreo_storage)
target_link_libraries(choreo_storage ${CHOREO_LIBRARY_SCOPE} choreo_core choreo_hdf5
                      PkgConfig::SNDFILE PkgConfig::MPG123 PkgConfig::SOXR PkgConfig::LIBZIP
                      PkgConfig::XXHASH nlohmann_json::nlohmann_json)
