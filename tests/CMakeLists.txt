# One GoogleTest executable per folder of tests/, one test file per unit inside it.
include(GoogleTest)

file(GLOB support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(choreo_test_support STATIC ${support_sources})
target_include_directories(choreo_test_support PUBLIC ${PROJECT_SOURCE_DIR})
# headless_browser reads screenshots (PNG) with Cairo; synthetic_dp makes instances of search's DP.
target_link_libraries(choreo_test_support PUBLIC choreo_options choreo_core choreo_storage
                                                 choreo_search PkgConfig::CAIRO GTest::gtest)
target_compile_definitions(choreo_test_support PRIVATE
  CHOREO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CHOREO_BINARY_PATH="$<TARGET_FILE:choreo>"
  CHOREO_TEST_TMP="${PROJECT_BINARY_DIR}/test-tmp")

function(choreo_test_executable target sources)
  add_executable(${target} ${sources})
  # A unity build: each compile takes CHOREO_UNITY_BATCH files of the folder at once, so the
  # GoogleTest, Eigen and choreo headers are parsed once per batch, not once per file
  # (docs/architecture.md, "Build"). File-local names must therefore be unique in the folder.
  set_target_properties(${target} PROPERTIES UNITY_BUILD ${CHOREO_UNITY_TESTS}
                                             UNITY_BUILD_BATCH_SIZE ${CHOREO_UNITY_BATCH})
  target_link_libraries(${target} PRIVATE choreo_test_support choreo_core choreo_storage
                                          choreo_preview choreo_indexer choreo_eval choreo_search
                                          choreo_synth
                                          choreo_bench_quality
                                          GTest::gtest_main GTest::gmock
                                          nlohmann_json::nlohmann_json)
  add_dependencies(${target} choreo)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 120 DISCOVERY_MODE PRE_TEST
                       TEST_FILTER "-*Tools.*" PROPERTIES TIMEOUT 900 ${ARGN})
  # Suites named <Something>Tools drive outside programs on choreo's outputs (Blender, the glTF
  # validator): ctest label `tools`, which the ASan pass of scripts/check.sh leaves out.
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 120 DISCOVERY_MODE PRE_TEST
                       TEST_FILTER "*Tools.*" PROPERTIES TIMEOUT 900 LABELS tools ${ARGN})
endfunction()

# Browser tests (<folder>/*_browser_test.cpp) measure a page's frame rate in headless Chromium:
# they get their own executable, run alone so other tests do not compete for the cores.
function(choreo_test_suite folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  list(FILTER sources EXCLUDE REGEX "_browser_test\\.cpp$")
  if(sources)
    choreo_test_executable(choreo_${folder}_tests "${sources}")
  endif()
endfunction()

foreach(folder core storage preview synth eval indexer search bench cli)
  choreo_test_suite(${folder})
endforeach()
file(GLOB browser_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*_browser_test.cpp)
if(browser_sources)
  choreo_test_executable(choreo_browser_tests "${browser_sources}" RUN_SERIAL TRUE)
endif()
# Runs under mpirun (tests/mpi): they drive an outside program, so they carry the `tools` label
# (the ASan pass skips it).
file(GLOB mpi_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cpp)
if(mpi_sources)
  choreo_test_executable(choreo_mpi_tests "${mpi_sources}" LABELS tools)
endif()

# `import choreo` (tests/python/, pytest): one ctest per test file, on the module of this build
# tree and the `choreo` binary its outputs are compared with. Label `tools`: the ASan pass, which
# does not build the module, skips them.
if(CHOREO_PYTHON)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(test_file ${python_tests})
    get_filename_component(stem ${test_file} NAME_WE)
    string(REGEX REPLACE "^test_" "python_" name ${stem})
    add_test(NAME ${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(${name} PROPERTIES LABELS tools TIMEOUT 300
                         ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CHOREO_BINARY=$<TARGET_FILE:choreo>")
  endforeach()
endif()
