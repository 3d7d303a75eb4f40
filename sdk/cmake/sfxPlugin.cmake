# sfx_add_plugin(NAME SOURCES src... [LIBRARIES lib...])
#
# Builds one sfx plugin library as a MODULE named NAME (kebab-case, the plugin's folder name).
# Its source must define the entry with SFX_PLUGIN_LIBRARY(<NAME with '-' -> '_'>, "version").
# Used by every in-tree plugin and, after find_package(sfx), by plugins built out of tree.
# In-tree, the same sources are also collected for the static plugin bundle used by the tests.
function(sfx_add_plugin name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "sfx_add_plugin(${name}): SOURCES is required")
  endif()
  if(NOT name MATCHES "^[a-z][a-z0-9]*(-[a-z0-9]+)*$")
    message(FATAL_ERROR "sfx_add_plugin(${name}): plugin names are kebab-case ([a-z0-9-])")
  endif()
  string(REPLACE "-" "_" id "${name}")
  set(target "sfx-plugin-${name}")

  add_library(${target} MODULE ${ARG_SOURCES})
  target_compile_definitions(${target} PRIVATE SFX_PLUGIN_SHARED_LIBRARY)
  if(TARGET sfx)
    target_link_libraries(${target} PRIVATE sfx ${ARG_LIBRARIES})
  else()
    target_link_libraries(${target} PRIVATE sfx::sfx ${ARG_LIBRARIES})
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX "" OUTPUT_NAME "${name}"
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  if(DEFINED SFX_PLUGIN_OUTPUT_DIR)
    set_target_properties(${target} PROPERTIES
      LIBRARY_OUTPUT_DIRECTORY "${SFX_PLUGIN_OUTPUT_DIR}"
      INSTALL_RPATH "$ORIGIN/../..")
    install(TARGETS ${target} LIBRARY DESTINATION "${SFX_PLUGIN_INSTALL_DIR}")
    # Collected for the static bundle (tests link plugins statically too).
    set(sources "")
    foreach(s IN LISTS ARG_SOURCES)
      get_filename_component(abs "${s}" ABSOLUTE)
      list(APPEND sources "${abs}")
    endforeach()
    set_property(GLOBAL APPEND PROPERTY SFX_BUILTIN_PLUGIN_IDS "${id}")
    set_property(GLOBAL APPEND PROPERTY SFX_BUILTIN_PLUGIN_SOURCES "${sources}")
    set_property(GLOBAL APPEND PROPERTY SFX_BUILTIN_PLUGIN_LIBRARIES "${ARG_LIBRARIES}")
  endif()
endfunction()
