# SIGKILL at several points of a real `sfx run`, then a rerun: nothing lost, nothing corrupt.
sfx_add_test(test_interrupt SOURCES test_interrupt.cpp
             LIBRARIES nlohmann_json::nlohmann_json SQLite::SQLite3 LABELS integration)
target_compile_definitions(test_interrupt PRIVATE SFX_EXECUTABLE="$<TARGET_FILE:sfx-cli>")
add_dependencies(test_interrupt sfx-cli)
get_property(plugin_ids GLOBAL PROPERTY SFX_BUILTIN_PLUGIN_IDS)
foreach(id IN LISTS plugin_ids)
  string(REPLACE "_" "-" name "${id}")
  add_dependencies(test_interrupt sfx-plugin-${name})
endforeach()
