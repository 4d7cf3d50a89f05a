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
pkg_check_modules(LIBS REQUIRED IMPORTED_TARGET sndfile libmpg123 soxr fftw3f libzip zlib libxxhash hdf5-serial)

set(sanitize -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
# The uninstrumented rest of choreo, in dependency order.
set(choreo_libraries ${CHOREO_LIBRARY_DIR}/indexer/libchoreo_indexer.a
    ${CHOREO_LIBRARY_DIR}/storage/libchoreo_storage.a ${CHOREO_LIBRARY_DIR}/core/libchoreo_core.a)

# The readers under test, instrumented, each compiled once for all the targets (a target that
# does not call a reader carries its unused code, which changes nothing for libFuzzer).
set(reader_sources storage/smpl_pickle_reader.cpp storage/numpy_pickle.cpp storage/numpy_array.cpp
                   storage/npz.cpp storage/bvh.cpp indexer/corpus.cpp storage/dance_database.cpp
                   storage/database_settings.cpp storage/audio_file.cpp)
list(TRANSFORM reader_sources PREPEND "${root}/")
# -gline-tables-only: a finding's stack trace keeps file and line, at a fraction of -g's cost.
# NDEBUG as in the release libraries they link.
set(fuzz_compile_options -O1 -gline-tables-only -DNDEBUG ${sanitize})
add_library(choreo_fuzz_readers OBJECT ${reader_sources})
target_include_directories(choreo_fuzz_readers PRIVATE ${root})
target_compile_options(choreo_fuzz_readers PRIVATE ${fuzz_compile_options})
target_link_libraries(choreo_fuzz_readers PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json
                                                  PkgConfig::LIBS TBB::tbb)

# choreo_fuzzer(<name>): fuzz/<name>_fuzzer.cpp with the instrumented readers.
function(choreo_fuzzer name)
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp $<TARGET_OBJECTS:choreo_fuzz_readers>)
  target_include_directories(${name}_fuzzer PRIVATE ${root})
  target_compile_options(${name}_fuzzer PRIVATE ${fuzz_compile_options})
  target_link_options(${name}_fuzzer PRIVATE ${sanitize})
  target_link_libraries(${name}_fuzzer PRIVATE ${choreo_libraries} PkgConfig::LIBS TBB::tbb
                                               Eigen3::Eigen nlohmann_json::nlohmann_json gomp)
endfunction()

foreach(name pickle npz bvh csv_manifest database_manifest wav)
  choreo_fuzzer(${name})
endforeach()
