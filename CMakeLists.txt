cmake_minimum_required(VERSION 3.22)
project(choreo VERSION 0.1.0 LANGUAGES C CXX)

# Music-driven choreography by retrieval: see README.md and docs/architecture.md.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CHOREO_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(CHOREO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CHOREO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CHOREO_BUILD_BENCH "Build the benchmarks" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ChoreoDependencies)
include(ChoreoTargets)
include(ChoreoVersion)

add_subdirectory(core)
add_subdirectory(storage)
add_subdirectory(preview)
add_subdirectory(eval)
add_subdirectory(indexer)
add_subdirectory(search)
# The quality suite is a library `choreo bench --quality` links, so it builds without the benchmarks.
add_subdirectory(bench/quality)
add_subdirectory(cli)
if(CHOREO_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CHOREO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
