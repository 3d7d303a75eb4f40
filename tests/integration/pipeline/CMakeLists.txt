sfx_add_test(test_pipeline SOURCES test_pipeline.cpp test_robustness.cpp LIBRARIES sfx_builtin_plugins nlohmann_json::nlohmann_json
             LABELS integration)
