# Plugins that throw, return NaN/inf or the wrong number of values, built as real plugin files
# (the registry fixture pattern) and run through the real `sfx run`.
set(fault_dir "${CMAKE_CURRENT_BINARY_DIR}/plugins")
foreach(f fault_mappings fault_measurings fault_distances)
  add_library(fixture-${f} MODULE fixtures/${f}.cpp)
  target_link_libraries(fixture-${f} PRIVATE sfx)
  target_compile_definitions(fixture-${f} PRIVATE SFX_PLUGIN_SHARED_LIBRARY)
  set_target_properties(fixture-${f} PROPERTIES PREFIX "" OUTPUT_NAME "${f}"
    LIBRARY_OUTPUT_DIRECTORY "${fault_dir}" CXX_VISIBILITY_PRESET hidden)
endforeach()

sfx_add_test(test_plugin_faults SOURCES test_plugin_faults.cpp LIBRARIES nlohmann_json::nlohmann_json
             LABELS integration)
target_compile_definitions(test_plugin_faults PRIVATE SFX_EXECUTABLE="$<TARGET_FILE:sfx-cli>"
                           SFX_FAULT_PLUGIN_DIR="${fault_dir}")
add_dependencies(test_plugin_faults sfx-cli fixture-fault_mappings fixture-fault_measurings fixture-fault_distances)
get_property(plugin_ids GLOBAL PROPERTY SFX_BUILTIN_PLUGIN_IDS)
foreach(id IN LISTS plugin_ids)
  string(REPLACE "_" "-" name "${id}")
  add_dependencies(test_plugin_faults sfx-plugin-${name})
endforeach()
