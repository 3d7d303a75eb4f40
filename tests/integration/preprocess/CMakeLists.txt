sfx_add_test(test_preprocess_dataset
  SOURCES test_preprocess_dataset.cpp ../../unit/preprocess/preprocess_checks.cpp
  LABELS dataset)
