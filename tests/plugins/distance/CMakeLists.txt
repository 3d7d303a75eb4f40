# The matching, hausdorff and wasserstein distance plugins, linked statically.
sfx_add_test(test_distance_plugins SOURCES test_distance_plugins.cpp LIBRARIES sfx_builtin_plugins)
