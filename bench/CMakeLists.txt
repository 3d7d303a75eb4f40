# Benchmarks: each folder owns a CMakeLists.txt. They are not tests; CI builds them and runs each
# once on a small input (label `bench-smoke`). bench/run_all.sh runs all of them and prints one
# table (see bench/README.md).

set(SFX_BENCH_DATASET_DIR "${PROJECT_SOURCE_DIR}/../shared/datasets/shrec07-watertight")
if(DEFINED SFX_DATASET_DIR)
  set(SFX_BENCH_DATASET_DIR "${SFX_DATASET_DIR}")
endif()

# sfx_bench_uses_plugins(<target>): the target links libsfx, sees bench/common/ and gets
# SFX_BENCH_PLUGIN_FILES (every mapping and measuring plugin library, '|'-separated, built first)
# and SFX_BENCH_DATASET_DIR, so that it loads the plugins through the registry as `sfx` does.
set(sfx_bench_plugins barycenter-distance bounding-sphere-distance integral-geodesic curvature-geodesic
    area radius-min radius-max radius-avg boundary-up-length boundary-down-length cone-up-area
    cone-down-area bbox-pair-1 bbox-pair-2 bbox-pair-3 mapping-value)
function(sfx_bench_uses_plugins target)
  target_link_libraries(${target} PRIVATE sfx)
  target_include_directories(${target} PRIVATE "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/common")
  set(files "")
  foreach(p IN LISTS sfx_bench_plugins)
    add_dependencies(${target} sfx-plugin-${p})
    list(APPEND files "$<TARGET_FILE:sfx-plugin-${p}>")
  endforeach()
  string(REPLACE ";" "|" files "${files}")
  target_compile_definitions(${target} PRIVATE
    SFX_BENCH_PLUGIN_FILES="${files}"
    SFX_BENCH_DATASET_DIR="${SFX_BENCH_DATASET_DIR}")
endfunction()

# sfx_bench_smoke(<target> [ARGS...]): CI runs the bench once on a small input. Every bench reads
# the real dataset, hence also the `dataset` label (ctest -LE dataset skips them).
function(sfx_bench_smoke target)
  if(SFX_BUILD_TESTS)
    add_test(NAME ${target}_smoke COMMAND ${target} --quick ${ARGN})
    set_tests_properties(${target}_smoke PROPERTIES LABELS "bench-smoke;dataset" TIMEOUT 120)
  endif()
endfunction()

file(GLOB entries RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/*")
list(SORT entries)
foreach(entry IN LISTS entries)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${entry}/CMakeLists.txt")
    add_subdirectory(${entry})
  endif()
endforeach()
