sfx_add_test(test_synth
  SOURCES test_synth.cpp test_synth_dataset.cpp synth_test_support.cpp
  LIBRARIES Eigen3::Eigen)
