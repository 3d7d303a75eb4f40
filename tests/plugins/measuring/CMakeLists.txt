sfx_add_test(test_measuring
  SOURCES hand_built_test.cpp bbox_test.cpp analytic_test.cpp real_data_test.cpp
          shared_plugin_test.cpp
  LIBRARIES sfx_builtin_plugins)
# shared_plugin_test.cpp loads the measuring plugins' shared libraries from the build tree.
foreach(plugin area radius-min radius-max radius-avg boundary-up-length boundary-down-length
               cone-up-area cone-down-area mapping-value bbox-pair-1 bbox-pair-2 bbox-pair-3)
  add_dependencies(test_measuring sfx-plugin-${plugin})
endforeach()

sfx_add_test(test_measuring_dataset
  SOURCES dataset_test.cpp
  LIBRARIES sfx_builtin_plugins
  LABELS dataset)
