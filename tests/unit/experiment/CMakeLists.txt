sfx_add_test(test_experiment_config SOURCES test_config.cpp test_dataset.cpp)
