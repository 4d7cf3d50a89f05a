# The one `choreo` binary. Each command lives in commands/<name>.cpp and registers itself.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(choreo ${cli_sources})
target_include_directories(choreo PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(choreo PRIVATE choreo_options choreo_core choreo_storage choreo_preview
                                     choreo_indexer choreo_eval choreo_search choreo_synth
                                     choreo_bench_quality
                                     choreo_flann CLI11::CLI11
                                     nlohmann_json::nlohmann_json)
# build/choreo, where the README says it is.
set_target_properties(choreo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(CHOREO_MPI)
  target_link_libraries(choreo PRIVATE choreo_mpi)
  target_compile_definitions(choreo PRIVATE CHOREO_MPI=1)
endif()
