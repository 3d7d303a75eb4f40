# The d2 and spherical-harmonics descriptor plugins, linked statically (TBB: concurrent calls).
sfx_add_test(test_descriptor_plugins SOURCES test_descriptor_plugins.cpp descriptor_support.cpp
  LIBRARIES sfx_builtin_plugins TBB::tbb)
# The same on real SHREC 2007 meshes.
sfx_add_test(test_descriptor_dataset SOURCES test_descriptor_dataset.cpp descriptor_support.cpp
  LIBRARIES sfx_builtin_plugins LABELS dataset)
# Time per mesh on SHREC 2007 meshes (not a test): bench_descriptor_plugins [mesh files...]
add_executable(bench_descriptor_plugins bench_descriptor_plugins.cpp descriptor_support.cpp)
target_link_libraries(bench_descriptor_plugins PRIVATE sfx sfx_builtin_plugins)
target_compile_definitions(bench_descriptor_plugins PRIVATE SFX_DATASET_DIR="${SFX_DATASET_DIR}")
