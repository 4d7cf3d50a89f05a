# Coverage-guided fuzzing of choreo's readers with libFuzzer (docs/testing.md, "Fuzzing"). A
# project of its own, built with clang: only the reader sources are compiled here, instrumented
# (-fsanitize=fuzzer,address,undefined); what they call beyond the readers comes from a release
# build's static libraries (CHOREO_LIBRARY_DIR), uninstrumented. scripts/fuzz.sh builds and runs it.
cmake_minimum_required(VERSION 3.18)
project(choreo_fuzz CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CHOREO_LIBRARY_DIR "" CACHE PATH "A release build of choreo (its core/, storage/, indexer/)")
if(NOT EXISTS "${CHOREO_LIBRARY_DIR}/storage/libchoreo_storage.a")
  message(FATAL_ERROR "CHOREO_LIBRARY_DIR=${CHOREO_LIBRARY_DIR}: no storage/libchoreo_storage.a")
endif()
get_filename_component(root "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)

find_package(PkgConfig REQUIRED)
find_package(TBB REQUIRED CONFIG)
find_package(Eigen3 3.3 REQUIRED CONFIG)
find_package(nlohmann_json 3.9 REQUIRED CONFIG)
pkg_check_modules(LIBS REQUIRED IMPORTED_TARGET sndfile libmpg123 soxr fftw3f zlib libxxhash hdf5-serial)

set(sanitize -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
# The uninstrumented rest of choreo, in dependency order.
set(choreo_libraries ${CHOREO_LIBRARY_DIR}/indexer/libchoreo_indexer.a
    ${CHOREO_LIBRARY_DIR}/storage/libchoreo_storage.a ${CHOREO_LIBRARY_DIR}/core/libchoreo_core.a)

# choreo_fuzzer(<name> <reader sources...>): fuzz/<name>_fuzzer.cpp with the sources it fuzzes.
function(choreo_fuzzer name)
  list(TRANSFORM ARGN PREPEND "${root}/")
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp ${ARGN})
  target_include_directories(${name}_fuzzer PRIVATE ${root})
  target_compile_options(${name}_fuzzer PRIVATE -O1 -g ${sanitize})
  target_link_options(${name}_fuzzer PRIVATE ${sanitize})
  target_link_libraries(${name}_fuzzer PRIVATE ${choreo_libraries} PkgConfig::LIBS TBB::tbb
                                               Eigen3::Eigen nlohmann_json::nlohmann_json gomp)
endfunction()

choreo_fuzzer(pickle storage/smpl_pickle_reader.cpp storage/numpy_pickle.cpp
              storage/numpy_array.cpp)
choreo_fuzzer(npz storage/npz.cpp storage/numpy_array.cpp storage/smpl_pickle_reader.cpp)
choreo_fuzzer(bvh storage/bvh.cpp)
choreo_fuzzer(csv_manifest indexer/corpus.cpp)
choreo_fuzzer(database_manifest storage/dance_database.cpp storage/database_settings.cpp)
choreo_fuzzer(wav storage/audio_file.cpp)
