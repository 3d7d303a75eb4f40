sfx_add_test(test_measuring
  SOURCES hand_built_test.cpp bbox_test.cpp analytic_test.cpp real_data_test.cpp
          shared_plugin_test.cpp
  LIBRARIES sfx_builtin_plugins)
# shared_plugin_test.cpp loads the measuring plugins' shared libraries from the build tree (every
# built-in plugin file, so that the list is the one sfx_add_plugin() keeps).
get_property(plugin_ids GLOBAL PROPERTY SFX_BUILTIN_PLUGIN_IDS)
foreach(id IN LISTS plugin_ids)
  string(REPLACE "_" "-" name "${id}")
  add_dependencies(test_measuring sfx-plugin-${name})
endforeach()

sfx_add_test(test_measuring_dataset
  SOURCES dataset_test.cpp
  LIBRARIES sfx_builtin_plugins
  LABELS dataset)
