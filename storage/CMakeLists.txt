choreo_library(choreo_storage)
target_link_libraries(choreo_storage ${CHOREO_LIBRARY_SCOPE} choreo_core PkgConfig::HDF5 PkgConfig::SNDFILE PkgConfig::SOXR PkgConfig::CAIRO PkgConfig::ZLIB
                                            nlohmann_json::nlohmann_json)

# The HTML preview's page (storage/preview/*), embedded into the binary as a generated header.
set(preview_assets ${CMAKE_CURRENT_SOURCE_DIR}/preview/player.html
                   ${CMAKE_CURRENT_SOURCE_DIR}/preview/player.css
                   ${CMAKE_CURRENT_SOURCE_DIR}/preview/player.js)
set(preview_header ${PROJECT_BINARY_DIR}/generated/storage/preview_assets.h)
list(JOIN preview_assets "|" preview_files)
add_custom_command(
  OUTPUT ${preview_header}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${preview_header}
          "-DNAMES=kPlayerHtml|kPlayerCss|kPlayerJs" "-DFILES=${preview_files}"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${preview_assets} ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding the HTML preview page" VERBATIM)
target_sources(choreo_storage PRIVATE ${preview_header})
