# Showing a dance: the self-contained HTML player (with the song transcoded to Ogg Vorbis) and
# the Cairo contact sheet. Above core and storage, so only what draws links Cairo and fontconfig.
choreo_library(choreo_preview)
target_link_libraries(choreo_preview ${CHOREO_LIBRARY_SCOPE} choreo_core choreo_storage
                      PkgConfig::SNDFILE PkgConfig::CAIRO PkgConfig::FONTCONFIG
                      nlohmann_json::nlohmann_json)

# The player page (preview/player/*), embedded into the binary as a generated header.
set(player_assets ${CMAKE_CURRENT_SOURCE_DIR}/player/player.html
                  ${CMAKE_CURRENT_SOURCE_DIR}/player/player.css
                  ${CMAKE_CURRENT_SOURCE_DIR}/player/player.js)
set(player_header ${PROJECT_BINARY_DIR}/generated/preview/player_assets.h)
list(JOIN player_assets "|" player_files)
add_custom_command(
  OUTPUT ${player_header}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${player_header}
          "-DNAMES=kPlayerHtml|kPlayerCss|kPlayerJs" "-DFILES=${player_files}"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${player_assets} ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding the HTML preview page" VERBATIM)
target_sources(choreo_preview PRIVATE ${player_header})
