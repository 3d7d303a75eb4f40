# Links the command table (sfx_cli_commands) to check the help of every command against it.
sfx_add_test(test_cli SOURCES test_cli.cpp LIBRARIES sfx_cli_commands nlohmann_json::nlohmann_json LABELS integration)
target_compile_definitions(test_cli PRIVATE SFX_EXECUTABLE="$<TARGET_FILE:sfx-cli>")
add_dependencies(test_cli sfx-cli)
get_property(plugin_ids GLOBAL PROPERTY SFX_BUILTIN_PLUGIN_IDS)
foreach(id IN LISTS plugin_ids)
  string(REPLACE "_" "-" name "${id}")
  add_dependencies(test_cli sfx-plugin-${name})
endforeach()
