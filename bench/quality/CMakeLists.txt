# The quality suite (`choreo bench --quality`, bench_quality): generates through search/, scores
# through eval/; a library so the CLI links it even when the benchmarks are not built.
choreo_library(choreo_bench_quality)
target_link_libraries(choreo_bench_quality ${CHOREO_LIBRARY_SCOPE} choreo_core choreo_storage
                      choreo_eval choreo_indexer choreo_search choreo_synth nlohmann_json::nlohmann_json)
target_compile_definitions(choreo_bench_quality PRIVATE CHOREO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
