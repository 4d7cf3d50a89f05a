# `import choreo` (docs/python.md): pybind11 bindings over the choreo libraries, one file per area.
# The module lands in build/python/, which PYTHONPATH names to import it from the build tree.
file(GLOB python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(choreo_python MODULE NO_EXTRAS ${python_sources})
set_target_properties(choreo_python PROPERTIES OUTPUT_NAME choreo
                                               LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(choreo_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(choreo_python PRIVATE choreo_options choreo_core choreo_storage
                                            choreo_indexer choreo_eval choreo_search
                                            nlohmann_json::nlohmann_json)
