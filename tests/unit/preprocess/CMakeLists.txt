sfx_add_test(test_preprocess SOURCES test_preprocess.cpp test_point_cloud.cpp test_merge_components.cpp
  preprocess_checks.cpp)
sfx_add_test(test_merge_components_dataset SOURCES test_merge_components_dataset.cpp preprocess_checks.cpp
  LABELS dataset)
