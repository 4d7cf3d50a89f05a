# Evaluation as a library (docs/eval.md): finding motions, their provenance and music, and the
# metrics' motion source, on core (the metrics) and storage (the files). `choreo eval` and the
# quality benchmark (bench/quality) use it.
choreo_library(choreo_eval)
target_link_libraries(choreo_eval ${CHOREO_LIBRARY_SCOPE} choreo_core choreo_storage
                                                          nlohmann_json::nlohmann_json)
