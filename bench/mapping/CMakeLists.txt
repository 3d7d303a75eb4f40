# Mapping functions f1..f4 on real meshes beside load+validate of the same mesh. The four plugins
# are loaded from their built shared libraries through the registry, as the `sfx` program does.
add_executable(bench_mapping bench_mapping.cpp)
target_link_libraries(bench_mapping PRIVATE sfx)
set(mapping_plugins barycenter-distance bounding-sphere-distance integral-geodesic curvature-geodesic)
set(plugin_files "")
foreach(p IN LISTS mapping_plugins)
  add_dependencies(bench_mapping sfx-plugin-${p})
  list(APPEND plugin_files "$<TARGET_FILE:sfx-plugin-${p}>")
endforeach()
string(REPLACE ";" "|" plugin_files "${plugin_files}")
set(SFX_BENCH_DATASET_DIR "${PROJECT_SOURCE_DIR}/../shared/datasets/shrec07-watertight")
if(DEFINED SFX_DATASET_DIR)
  set(SFX_BENCH_DATASET_DIR "${SFX_DATASET_DIR}")
endif()
target_compile_definitions(bench_mapping PRIVATE
  SFX_BENCH_PLUGIN_FILES="${plugin_files}"
  SFX_BENCH_DATASET_DIR="${SFX_BENCH_DATASET_DIR}")
if(SFX_BUILD_TESTS)
  add_test(NAME bench_mapping_smoke COMMAND bench_mapping --quick)
  set_tests_properties(bench_mapping_smoke PROPERTIES LABELS bench-smoke TIMEOUT 60)
endif()
