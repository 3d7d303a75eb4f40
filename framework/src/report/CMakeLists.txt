# The HTML report. The vendored Vega scripts (framework/report-assets/) and their licence texts are
# compiled into libsfx: embed_assets.cmake turns them into report_assets.cpp at build time (no
# run-time file lookup).
set(report_asset_dir "${PROJECT_SOURCE_DIR}/framework/report-assets")
set(report_assets vega.min.js vega-lite.min.js vega-embed.min.js)  # load order
# Shown in every page's licences section, in this order.
set(report_texts LICENSE.vega LICENSE.vega-lite LICENSE.vega-embed THIRD-PARTY-NOTICES)
set(report_asset_files "")
foreach(asset IN LISTS report_assets report_texts)
  list(APPEND report_asset_files "${report_asset_dir}/${asset}")
endforeach()
set(report_assets_cpp "${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp")
string(REPLACE ";" "," report_assets_arg "${report_assets}")  # a list would split the argument
string(REPLACE ";" "," report_texts_arg "${report_texts}")
add_custom_command(
  OUTPUT "${report_assets_cpp}"
  COMMAND "${CMAKE_COMMAND}" "-DOUTPUT=${report_assets_cpp}" "-DASSET_DIR=${report_asset_dir}"
          "-DASSETS=${report_assets_arg}" "-DTEXTS=${report_texts_arg}" -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake"
  DEPENDS ${report_asset_files} "${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake"
  COMMENT "Embedding the report's plotting libraries and their licences"
  VERBATIM)
# The command lives in this directory but libsfx is defined one level up: a custom target here
# runs it, and libsfx waits for that target.
add_custom_target(sfx_report_assets DEPENDS "${report_assets_cpp}")
add_dependencies(sfx sfx_report_assets)
set_source_files_properties("${report_assets_cpp}" TARGET_DIRECTORY sfx PROPERTIES GENERATED TRUE)

target_sources(sfx PRIVATE
  charts.cpp
  html.cpp
  report.cpp
  "${report_assets_cpp}")
