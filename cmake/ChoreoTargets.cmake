# Compiler settings shared by every choreo target.
add_library(choreo_options INTERFACE)
target_compile_options(choreo_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                -Wnon-virtual-dtor -Wno-deprecated-declarations)
if(CHOREO_WERROR)
  target_compile_options(choreo_options INTERFACE -Werror)
endif()
# OpenMP supplies `omp simd` directives; threads come from TBB (docs/architecture.md, "Threads").
target_link_libraries(choreo_options INTERFACE OpenMP::OpenMP_CXX)
# -fopenmp would also make Eigen split large matrix products over OpenMP threads: outside TBB's
# -j limit, and with thread-count-dependent blocking (so not byte-reproducible). TBB parallelises.
target_compile_definitions(choreo_options INTERFACE EIGEN_DONT_PARALLELIZE)
if(CHOREO_SANITIZE)
  target_compile_options(choreo_options INTERFACE -fsanitize=address,undefined
                                                  -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(choreo_options INTERFACE -fsanitize=address,undefined)
  # GCC's flow analysis sees through ASan's instrumentation badly and reports uninitialised values
  # in the standard library (<regex>, std::function) that the release build, where the warning
  # stays an error, does not.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(choreo_options INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()

# choreo_library(<name> <folder>): one static library per top-level folder, from every .cpp in it.
# Folders list their own dependencies with target_link_libraries after the call.
function(choreo_library name)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(sources)
    add_library(${name} STATIC ${sources})
    set(scope PUBLIC)
  else()
    add_library(${name} INTERFACE)  # a folder whose sources have not landed yet
    set(scope INTERFACE)
  endif()
  target_include_directories(${name} ${scope} ${PROJECT_SOURCE_DIR}
                                              ${PROJECT_BINARY_DIR}/generated)
  target_link_libraries(${name} ${scope} choreo_options)
  if(CHOREO_PYTHON AND scope STREQUAL "PUBLIC")
    # The Python module is a shared object that links these static libraries.
    set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
  set(CHOREO_LIBRARY_SCOPE ${scope} PARENT_SCOPE)
endfunction()
