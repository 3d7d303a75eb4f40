# Real plugin files built for the loader tests, each in its own folder.
set(fixture_root "${CMAKE_CURRENT_BINARY_DIR}/fixtures")
function(sfx_fixture_plugin name)
  add_library(fixture-${name} MODULE fixtures/${name}.cpp)
  target_link_libraries(fixture-${name} PRIVATE sfx)
  target_compile_definitions(fixture-${name} PRIVATE SFX_PLUGIN_SHARED_LIBRARY)
  set_target_properties(fixture-${name} PROPERTIES PREFIX "" OUTPUT_NAME "${name}"
    LIBRARY_OUTPUT_DIRECTORY "${fixture_root}/${name}" CXX_VISIBILITY_PRESET hidden)
endfunction()
foreach(f good wrong_api wrong_abi duplicate unloadable unloadable_cpp no_entry bad_descriptor)
  sfx_fixture_plugin(${f})
endforeach()
# Unresolved on purpose: dlopen(RTLD_NOW) must fail with the loader's own message.
target_link_options(fixture-unloadable PRIVATE -Wl,--allow-shlib-undefined -Wl,-z,undefs)
target_link_options(fixture-unloadable_cpp PRIVATE -Wl,--allow-shlib-undefined -Wl,-z,undefs)

sfx_add_test(test_registry SOURCES test_registry.cpp LIBRARIES sfx_builtin_plugins)
target_compile_definitions(test_registry PRIVATE SFX_FIXTURE_DIR="${fixture_root}")
add_dependencies(test_registry fixture-good fixture-wrong_api fixture-wrong_abi fixture-duplicate
  fixture-unloadable fixture-unloadable_cpp fixture-no_entry fixture-bad_descriptor)
# The built-in plugin files must exist before the test that loads them.
get_property(plugin_ids GLOBAL PROPERTY SFX_BUILTIN_PLUGIN_IDS)
foreach(id IN LISTS plugin_ids)
  string(REPLACE "_" "-" name "${id}")
  add_dependencies(test_registry sfx-plugin-${name})
endforeach()
