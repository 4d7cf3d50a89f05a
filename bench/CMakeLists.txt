# Benchmarks: each bench/<name>_bench.cpp is an executable `bench_<name>` that prints a table.
# Google Benchmark micro-benchmarks use benchmark::benchmark; end-to-end suites print their own.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${bench_sources})
  get_filename_component(stem ${source} NAME_WE)
  string(REGEX REPLACE "_bench$" "" name ${stem})
  add_executable(bench_${name} ${source})
  target_include_directories(bench_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(bench_${name} PRIVATE choreo_options choreo_core choreo_storage
                                              choreo_preview choreo_indexer choreo_search choreo_synth
                                              choreo_bench_quality
                                              benchmark::benchmark
                                              nlohmann_json::nlohmann_json)
endforeach()
